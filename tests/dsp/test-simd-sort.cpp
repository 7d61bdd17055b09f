/* gst-lspf: the simd histograms' sort of box keys against std::sort
 *
 * The boxes of a batch are visited in the order of their keys (rows,
 * then columns, then the order given, in the low 16 bits); the radix
 * sort must give std::sort's order for keys of every shape: all
 * different, sharing bytes (passes skipped), an odd and an even number
 * of passes, one key, 65536 keys.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "lspf-dsp-simd.h"
#include "test-util.h"

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

/* Keys as sort_boxes makes them: the bits above 16 from @high, the low
 * 16 bits the position, 0 .. m-1. */
static std::vector<uint64_t>
keys_of (const std::vector<uint64_t> &high)
{
  std::vector<uint64_t> k (high.size ());
  for (size_t i = 0; i < high.size (); i++)
    k[i] = (high[i] & ~0xffffull) | (uint64_t) i;
  return k;
}

static int
sorts_alike (std::vector<uint64_t> keys)
{
  std::vector<uint64_t> want = keys, tmp (keys.size ());
  std::sort (want.begin (), want.end ());
  const uint64_t *got = lspf_simd::radix_sort_keys (keys.data (),
      tmp.data (), (int) keys.size ());
  return std::equal (want.begin (), want.end (), got);
}

int
main (void)
{
  std::mt19937_64 rng (7);
  /* which bytes above bit 16 vary: all six, one (one pass, odd), two
   * (even), none (every pass skipped), the key layout's y0 and x0 */
  const uint64_t masks[] = {
    ~0xffffull, 0xff0000ull, 0xff00ff000000ull, 0,
    0xfff0000000000000ull | 0xfff0000ull
  };
  const int sizes[] = { 1, 2, 3, 250, 1000, 4096, 65536 };

  for (uint64_t mask : masks)
    for (int m : sizes) {
      std::vector<uint64_t> high (m);
      for (uint64_t &h : high)
        h = (rng () << 16) & mask;
      CHECK (sorts_alike (keys_of (high)), "mask %#llx, %d keys",
          (unsigned long long) mask, m);
      /* already in order, and in reverse order */
      std::sort (high.begin (), high.end ());
      CHECK (sorts_alike (keys_of (high)), "sorted, mask %#llx, %d keys",
          (unsigned long long) mask, m);
      std::reverse (high.begin (), high.end ());
      CHECK (sorts_alike (keys_of (high)), "reversed, mask %#llx, %d keys",
          (unsigned long long) mask, m);
    }
  return test_summary ("simd-sort");
}
