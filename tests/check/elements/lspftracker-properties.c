/* gst-lspf: lspftracker's properties agree with the core's parameter table
 * and with docs/element.md
 *
 * Every row of lspf_config_params() is a property of the same name, type,
 * texts, range, default and flags; every property of the element has a
 * row in docs/element.md's table whose range, default and mutability are
 * the pspec's and whose meaning begins with its blurb, and every row there
 * is a property.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <string.h>

#include <gst/check/gstcheck.h>
#include <gst/check/gstharness.h>
#include <gst/video/video.h>
#include "lspf.h"

#define TABLE_FLAGS (G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING | \
    G_PARAM_STATIC_STRINGS)

static GType
row_value_type (const LspfParam * p, GParamSpec * pspec)
{
  switch (p->type) {
    case LSPF_PARAM_INT:
      return G_TYPE_INT;
    case LSPF_PARAM_DOUBLE:
      return G_TYPE_DOUBLE;
    case LSPF_PARAM_BOOLEAN:
      return G_TYPE_BOOLEAN;
    case LSPF_PARAM_UINT64:
      return G_TYPE_UINT64;
    case LSPF_PARAM_ENUM:
      /* Any enum type, checked value by value below. */
      return G_TYPE_IS_ENUM (pspec->value_type) ? pspec->value_type :
          G_TYPE_ENUM;
  }
  return G_TYPE_INVALID;
}

static void
check_row_range (const LspfParam * p, GParamSpec * pspec)
{
  if (G_IS_PARAM_SPEC_INT (pspec)) {
    GParamSpecInt *ps = G_PARAM_SPEC_INT (pspec);
    fail_unless (ps->minimum == p->min && ps->maximum == p->max
        && ps->default_value == p->def, "%s: range or default", p->name);
  } else if (G_IS_PARAM_SPEC_DOUBLE (pspec)) {
    GParamSpecDouble *ps = G_PARAM_SPEC_DOUBLE (pspec);
    fail_unless (ps->minimum == p->min && ps->maximum == p->max
        && ps->default_value == p->def, "%s: range or default", p->name);
  } else if (G_IS_PARAM_SPEC_BOOLEAN (pspec)) {
    fail_unless (G_PARAM_SPEC_BOOLEAN (pspec)->default_value ==
        (p->def != 0), "%s: default", p->name);
  } else if (G_IS_PARAM_SPEC_UINT64 (pspec)) {
    GParamSpecUInt64 *ps = G_PARAM_SPEC_UINT64 (pspec);
    fail_unless (ps->minimum == 0 && ps->maximum == G_MAXUINT64
        && ps->default_value == (guint64) p->def, "%s: range or default",
        p->name);
  } else {
    GParamSpecEnum *ps = G_PARAM_SPEC_ENUM (pspec);
    guint i, n = 0;

    while (p->names[n].nick)
      n++;
    fail_unless_equals_int (ps->enum_class->n_values, n);
    fail_unless_equals_int (p->max, n - 1);
    for (i = 0; i < n; i++) {
      GEnumValue *v = g_enum_get_value (ps->enum_class, i);
      fail_unless (v != NULL, "%s: no value %u", p->name, i);
      fail_unless_equals_string (v->value_nick, p->names[i].nick);
      fail_unless_equals_string (v->value_name, p->names[i].desc);
    }
    fail_unless_equals_int (ps->default_value, p->def);
  }
}

GST_START_TEST (test_table_is_the_properties)
{
  GstElement *e = gst_element_factory_make ("lspftracker", NULL);
  GObjectClass *klass;
  const LspfParam *p;
  gint i, n;

  fail_unless (e != NULL);
  klass = G_OBJECT_GET_CLASS (e);
  p = lspf_config_params (&n);
  fail_unless (n > 0);
  for (i = 0; i < n; i++) {
    GParamSpec *pspec = g_object_class_find_property (klass, p[i].name);

    fail_unless (pspec != NULL, "no property %s", p[i].name);
    fail_unless_equals_string (g_type_name (pspec->owner_type),
        "GstLspfTracker");
    fail_unless (pspec->value_type == row_value_type (&p[i], pspec),
        "%s: type %s", p[i].name, g_type_name (pspec->value_type));
    fail_unless_equals_int (pspec->flags, TABLE_FLAGS);
    fail_unless_equals_string (g_param_spec_get_nick (pspec), p[i].nick);
    fail_unless_equals_string (g_param_spec_get_blurb (pspec), p[i].blurb);
    fail_unless (p[i].doc && p[i].doc[0], "%s: no doc", p[i].name);
    fail_unless (p[i].since && g_regex_match_simple ("^[0-9]+\\.[0-9]+$",
            p[i].since, 0, 0), "%s: Since %s", p[i].name, p[i].since);
    fail_unless (p[i].type == LSPF_PARAM_BOOLEAN
        || p[i].type == LSPF_PARAM_UINT64 || p[i].invalid != NULL,
        "%s: no message for a value out of range", p[i].name);
    fail_unless (lspf_config_find_param (p[i].name) == &p[i]);
    check_row_range (&p[i], pspec);
  }
  gst_object_unref (e);
}

GST_END_TEST;

/* ---- docs/element.md ---- */

static gchar *
int_text (gint64 v)
{
  if (v == G_MAXINT)
    return g_strdup ("G_MAXINT");
  if (v == G_MAXUINT)
    return g_strdup ("0xffffffff");
  return g_strdup_printf ("%" G_GINT64_FORMAT, v);
}

/* The range and default docs/element.md writes for @pspec; the default is
 * NULL where the docs describe it in words. */
static void
pspec_texts (GParamSpec * pspec, gchar ** range, gchar ** def)
{
  *def = NULL;
  if (G_IS_PARAM_SPEC_INT (pspec)) {
    GParamSpecInt *ps = G_PARAM_SPEC_INT (pspec);
    gchar *lo = int_text (ps->minimum), *hi = int_text (ps->maximum);
    *range = g_strdup_printf ("%s – %s", lo, hi);
    *def = int_text (ps->default_value);
    g_free (lo);
    g_free (hi);
  } else if (G_IS_PARAM_SPEC_UINT (pspec)) {
    GParamSpecUInt *ps = G_PARAM_SPEC_UINT (pspec);
    *range = g_strdup_printf ("%u – 0x%x", ps->minimum, ps->maximum);
    *def = g_strdup_printf ("0x%08x", ps->default_value);
  } else if (G_IS_PARAM_SPEC_UINT64 (pspec)) {
    GParamSpecUInt64 *ps = G_PARAM_SPEC_UINT64 (pspec);
    fail_unless (ps->maximum == G_MAXUINT64);
    *range = g_strdup_printf ("%" G_GUINT64_FORMAT " – G_MAXUINT64",
        ps->minimum);
    *def = g_strdup_printf ("%" G_GUINT64_FORMAT, ps->default_value);
  } else if (G_IS_PARAM_SPEC_DOUBLE (pspec)) {
    GParamSpecDouble *ps = G_PARAM_SPEC_DOUBLE (pspec);
    *range = g_strdup_printf ("%g – %g", ps->minimum, ps->maximum);
    *def = g_strdup_printf ("%g", ps->default_value);
  } else if (G_IS_PARAM_SPEC_BOOLEAN (pspec)) {
    *range = g_strdup ("true, false");
    *def = g_strdup (G_PARAM_SPEC_BOOLEAN (pspec)->default_value ? "true" :
        "false");
  } else if (G_IS_PARAM_SPEC_ENUM (pspec)) {
    GParamSpecEnum *ps = G_PARAM_SPEC_ENUM (pspec);
    GString *s = g_string_new (NULL);
    guint i;

    for (i = 0; i < ps->enum_class->n_values; i++)
      g_string_append_printf (s, "%s%s", i ? ", " : "",
          ps->enum_class->values[i].value_nick);
    *range = g_string_free (s, FALSE);
    *def = g_strdup (g_enum_get_value (ps->enum_class,
            ps->default_value)->value_nick);
  } else {
    fail_unless (G_IS_PARAM_SPEC_STRING (pspec), "%s: unknown pspec type",
        pspec->name);
    *range = g_strdup ("string");
  }
}

/* The cells of docs/element.md's property rows, by property name. */
static GHashTable *
read_doc_rows (void)
{
  const gchar *root = g_getenv ("LSPF_SOURCE_ROOT");
  gchar *path, *text = NULL, **lines;
  GHashTable *rows = g_hash_table_new_full (g_str_hash, g_str_equal, g_free,
      (GDestroyNotify) g_strfreev);
  guint i;

  fail_unless (root != NULL, "LSPF_SOURCE_ROOT not set");
  path = g_build_filename (root, "docs", "element.md", NULL);
  fail_unless (g_file_get_contents (path, &text, NULL, NULL), "cannot read %s",
      path);
  lines = g_strsplit (text, "\n", -1);
  for (i = 0; lines[i]; i++) {
    gchar **cells;
    gchar *name;

    if (!g_str_has_prefix (lines[i], "| `"))
      continue;
    cells = g_strsplit (lines[i], " | ", -1);
    /* | `name` | range | default | mutable | meaning | */
    if (g_strv_length (cells) != 5)
      goto next;
    name = g_strndup (cells[0] + 3, strlen (cells[0]) - 4);
    if (!g_str_has_suffix (cells[4], " |")) {
      g_free (name);
      goto next;
    }
    cells[4][strlen (cells[4]) - 2] = '\0';
    fail_if (g_hash_table_contains (rows, name), "%s twice in the docs",
        name);
    g_hash_table_insert (rows, name, cells);
    continue;
  next:
    g_strfreev (cells);
  }
  g_strfreev (lines);
  g_free (text);
  g_free (path);
  return rows;
}

GST_START_TEST (test_docs_are_the_properties)
{
  GstElement *e = gst_element_factory_make ("lspftracker", NULL);
  GHashTable *rows = read_doc_rows ();
  GParamSpec **pspecs;
  guint i, n, mine = 0;

  pspecs = g_object_class_list_properties (G_OBJECT_GET_CLASS (e), &n);
  for (i = 0; i < n; i++) {
    GParamSpec *pspec = pspecs[i];
    gchar **cells, *range, *def;
    const gchar *mutability;

    if (pspec->owner_type != G_OBJECT_TYPE (e))
      continue;
    mine++;
    cells = g_hash_table_lookup (rows, pspec->name);
    fail_unless (cells != NULL, "%s has no row in docs/element.md",
        pspec->name);
    pspec_texts (pspec, &range, &def);
    fail_unless_equals_string (cells[1], range);
    if (def)
      fail_unless_equals_string (cells[2], def);
    mutability = !(pspec->flags & G_PARAM_WRITABLE) ? "read-only" :
        (pspec->flags & GST_PARAM_MUTABLE_PLAYING) ? "playing" : "ready";
    fail_unless_equals_string (cells[3], mutability);
    fail_unless (g_str_has_prefix (cells[4],
            g_param_spec_get_blurb (pspec)),
        "%s: the docs' meaning \"%s\" does not begin with the blurb \"%s\"",
        pspec->name, cells[4], g_param_spec_get_blurb (pspec));
    g_free (range);
    g_free (def);
  }
  /* And no row for a property that is not there. */
  fail_unless_equals_int (g_hash_table_size (rows), mine);

  g_free (pspecs);
  g_hash_table_unref (rows);
  gst_object_unref (e);
}

GST_END_TEST;

/* ---- the built-in preset ---- */

/* Whether property @p of @e holds the field of @p in @cfg. */
static gboolean
property_is (GstElement * e, const LspfParam * p, const LspfConfig * cfg)
{
  const void *f = LSPF_PARAM_FIELD ((LspfConfig *) cfg, p);
  GValue v = G_VALUE_INIT;
  gboolean same = FALSE;

  g_object_get_property (G_OBJECT (e), p->name, g_value_init (&v,
          G_PARAM_SPEC_VALUE_TYPE (g_object_class_find_property
              (G_OBJECT_GET_CLASS (e), p->name))));
  switch (p->type) {
    case LSPF_PARAM_INT:
      same = g_value_get_int (&v) == *(const int *) f;
      break;
    case LSPF_PARAM_DOUBLE:
      same = g_value_get_double (&v) == *(const double *) f;
      break;
    case LSPF_PARAM_BOOLEAN:
      same = !g_value_get_boolean (&v) == !*(const int *) f;
      break;
    case LSPF_PARAM_UINT64:
      same = g_value_get_uint64 (&v) == *(const uint64_t *) f;
      break;
    case LSPF_PARAM_ENUM:
      same = g_value_get_enum (&v) == *(const int *) f;
      break;
  }
  g_value_unset (&v);
  return same;
}

GST_START_TEST (test_paper_preset)
{
  GstElement *e = gst_element_factory_make ("lspftracker", NULL);
  GstPreset *preset = GST_PRESET (e);
  gchar **names, *comment = NULL;
  const LspfParam *p;
  LspfConfig want;
  gint i, n;

  names = gst_preset_get_preset_names (preset);
  fail_unless (names && g_strv_contains ((const gchar * const *) names,
          "paper"));
  g_strfreev (names);

  /* Only the paper's words are set: a property set before stays. */
  g_object_set (e, "num-particles", 500, "seed", (guint64) 7, NULL);
  fail_unless (gst_preset_load_preset (preset, "paper"));
  lspf_config_paper (&want);
  want.n_particles = 500;
  want.seed = 7;
  p = lspf_config_params (&n);
  for (i = 0; i < n; i++)
    fail_unless (property_is (e, &p[i], &want), "%s after the preset",
        p[i].name);

  /* Built in: not saved over, renamed or deleted; described. */
  fail_if (gst_preset_save_preset (preset, "paper"));
  fail_if (gst_preset_rename_preset (preset, "paper", "mine"));
  fail_if (gst_preset_delete_preset (preset, "paper"));
  fail_if (gst_preset_set_meta (preset, "paper", "comment", "x"));
  fail_unless (gst_preset_get_meta (preset, "paper", "comment", &comment));
  fail_unless (comment && strstr (comment, LSPF_PAPER_SETTINGS));
  g_free (comment);
  fail_if (gst_preset_load_preset (preset, "no-such-preset"));
  gst_object_unref (e);
}

GST_END_TEST;

/* The preset on an element about to track: the paper's model follows a
 * plain coloured square, and with nothing drawn every pixel passes
 * unchanged. */
GST_START_TEST (test_paper_preset_tracks)
{
  GstHarness *h = gst_harness_new ("lspftracker");
  GstElement *e = gst_harness_find_element (h, "lspftracker");
  gint frame, cx = 0, cy = 0;

  gst_harness_set_src_caps_str (h, "video/x-raw,format=RGB,width=64,"
      "height=48,framerate=25/1");
  g_object_set (e, "draw-rect", FALSE, "object-initial-x", 20,
      "object-initial-y", 10, "object-initial-width", 16,
      "object-initial-height", 16, NULL);
  fail_unless (gst_preset_load_preset (GST_PRESET (e), "paper"));
  for (frame = 0; frame < 10; frame++) {
    GstBuffer *in = gst_buffer_new_allocate (NULL, 64 * 48 * 3, NULL), *out;
    GstVideoRegionOfInterestMeta *roi;
    GstMapInfo m;
    gint x, y;

    gst_buffer_map (in, &m, GST_MAP_WRITE);
    memset (m.data, 40, m.size);
    /* a red square moving right one pixel a frame */
    for (y = 10; y < 26; y++)
      for (x = 20 + frame; x < 36 + frame; x++) {
        m.data[(y * 64 + x) * 3] = 230;
        m.data[(y * 64 + x) * 3 + 1] = 20;
        m.data[(y * 64 + x) * 3 + 2] = 20;
      }
    gst_buffer_unmap (in, &m);
    out = gst_harness_push_and_pull (h, gst_buffer_copy (in));
    fail_unless (out != NULL);
    gst_buffer_map (in, &m, GST_MAP_READ);
    fail_unless (gst_buffer_memcmp (out, 0, m.data, m.size) == 0,
        "frame %d changed", frame);
    gst_buffer_unmap (in, &m);
    roi = gst_buffer_get_video_region_of_interest_meta (out);
    fail_unless (roi != NULL, "frame %d: no box", frame);
    cx = (gint) (roi->x + roi->w / 2);
    cy = (gint) (roi->y + roi->h / 2);
    gst_buffer_unref (out);
    gst_buffer_unref (in);
  }
  /* the square's centre on the last frame: (37, 18) */
  fail_unless (ABS (cx - 37) <= 3 && ABS (cy - 18) <= 3,
      "box centre %d,%d", cx, cy);
  gst_object_unref (e);
  gst_harness_teardown (h);
}

GST_END_TEST;

static Suite *
lspftracker_properties_suite (void)
{
  Suite *s = suite_create ("lspftracker-properties");
  TCase *tc = tcase_create ("general");

  suite_add_tcase (s, tc);
  tcase_add_test (tc, test_table_is_the_properties);
  tcase_add_test (tc, test_docs_are_the_properties);
  tcase_add_test (tc, test_paper_preset);
  tcase_add_test (tc, test_paper_preset_tracks);
  return s;
}

GST_CHECK_MAIN (lspftracker_properties);
