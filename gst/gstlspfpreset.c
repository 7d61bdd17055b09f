/* gst-lspf: lspftracker's presets
 *
 * GstPreset's own presets (saved by an application in the user's preset
 * file) work as for any element; one is built in and always listed:
 * "paper", the tracker of Majumdar et al. (LSPF_PAPER_SETTINGS: one 8x8x8
 * HSV histogram of the box, no edges, no template or scale filter, a
 * global search thrown uniformly).
 * Loading it sets those properties and no others, as gst-launch would
 * from the same words, with the same effect (on a tracked target, from
 * the next frame: the colour model is made again, the template and the
 * scale filter stop).  It cannot be saved over, renamed or deleted.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <string.h>

#include "gstlspfpreset.h"
#include "lspf.h"

GST_DEBUG_CATEGORY_EXTERN (gst_lspf_tracker_debug);
#define GST_CAT_DEFAULT gst_lspf_tracker_debug

/* GstPreset's defaults (the preset files), for every other name. */
static GstPresetInterface parent_iface;

static gboolean
is_builtin (const gchar * name)
{
  return name && strcmp (name, GST_LSPF_PRESET_PAPER) == 0;
}

static gchar **
get_preset_names (GstPreset * preset)
{
  gchar **files = parent_iface.get_preset_names ?
      parent_iface.get_preset_names (preset) : NULL;
  guint n = files ? g_strv_length (files) : 0, i, k = 0;
  gchar **names = g_new0 (gchar *, n + 2);

  names[k++] = g_strdup (GST_LSPF_PRESET_PAPER);
  for (i = 0; i < n; i++)
    if (!is_builtin (files[i]))
      names[k++] = g_strdup (files[i]);
  g_strfreev (files);
  return names;
}

/* @name = @text as gst-launch reads it; FALSE (nothing set) when there is
 * no such property or the text is not one of its values. */
static gboolean
set_from_text (GObject * object, const gchar * name, const gchar * text)
{
  GParamSpec *pspec =
      g_object_class_find_property (G_OBJECT_GET_CLASS (object), name);
  GValue v = G_VALUE_INIT;
  gboolean ok;

  if (!pspec || !(pspec->flags & G_PARAM_WRITABLE))
    return FALSE;
  g_value_init (&v, G_PARAM_SPEC_VALUE_TYPE (pspec));
  ok = gst_value_deserialize (&v, text)
      && !g_param_value_validate (pspec, &v);
  if (ok)
    g_object_set_property (object, name, &v);
  g_value_unset (&v);
  return ok;
}

static gboolean
load_preset (GstPreset * preset, const gchar * name)
{
  gchar **words;
  gboolean ok = TRUE;
  guint i;

  if (!is_builtin (name))
    return parent_iface.load_preset ?
        parent_iface.load_preset (preset, name) : FALSE;
  words = g_strsplit (LSPF_PAPER_SETTINGS, " ", -1);
  for (i = 0; words[i]; i++) {
    gchar *eq = strchr (words[i], '=');
    if (!eq)
      continue;
    *eq = '\0';
    if (!set_from_text (G_OBJECT (preset), words[i], eq + 1)) {
      GST_WARNING_OBJECT (preset, "preset %s: cannot set %s to %s", name,
          words[i], eq + 1);
      ok = FALSE;
    }
  }
  g_strfreev (words);
  GST_INFO_OBJECT (preset, "loaded preset %s", name);
  return ok;
}

static gboolean
save_preset (GstPreset * preset, const gchar * name)
{
  if (is_builtin (name)) {
    GST_WARNING_OBJECT (preset, "%s is a built-in preset: not saved", name);
    return FALSE;
  }
  return parent_iface.save_preset ?
      parent_iface.save_preset (preset, name) : FALSE;
}

static gboolean
rename_preset (GstPreset * preset, const gchar * old_name,
    const gchar * new_name)
{
  if (is_builtin (old_name) || is_builtin (new_name)) {
    GST_WARNING_OBJECT (preset, "%s is a built-in preset: not renamed",
        GST_LSPF_PRESET_PAPER);
    return FALSE;
  }
  return parent_iface.rename_preset ?
      parent_iface.rename_preset (preset, old_name, new_name) : FALSE;
}

static gboolean
delete_preset (GstPreset * preset, const gchar * name)
{
  if (is_builtin (name)) {
    GST_WARNING_OBJECT (preset, "%s is a built-in preset: not deleted",
        name);
    return FALSE;
  }
  return parent_iface.delete_preset ?
      parent_iface.delete_preset (preset, name) : FALSE;
}

static gboolean
set_meta (GstPreset * preset, const gchar * name, const gchar * tag,
    const gchar * value)
{
  if (is_builtin (name))
    return FALSE;
  return parent_iface.set_meta ?
      parent_iface.set_meta (preset, name, tag, value) : FALSE;
}

static gboolean
get_meta (GstPreset * preset, const gchar * name, const gchar * tag,
    gchar ** value)
{
  if (is_builtin (name)) {
    *value = g_strcmp0 (tag, "comment") == 0 ?
        g_strdup ("The tracker of Majumdar et al.: " LSPF_PAPER_SETTINGS) :
        NULL;
    return *value != NULL;
  }
  return parent_iface.get_meta ?
      parent_iface.get_meta (preset, name, tag, value) : FALSE;
}

void
gst_lspf_tracker_preset_init (gpointer g_iface, gpointer iface_data)
{
  GstPresetInterface *iface = g_iface;

  /* The interface arrives with GstPreset's default functions in it. */
  parent_iface = *iface;
  iface->get_preset_names = get_preset_names;
  iface->load_preset = load_preset;
  iface->save_preset = save_preset;
  iface->rename_preset = rename_preset;
  iface->delete_preset = delete_preset;
  iface->set_meta = set_meta;
  iface->get_meta = get_meta;
}
