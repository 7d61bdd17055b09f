/* gst-lspf: the tracker's parameters as properties of lspftracker
 *
 * Every row of the core's parameter table (lspf_config_params()) is one
 * property, installed, set and got here by the row: the element numbers
 * them from its own last property on and hands over prop_id - PROP_LAST.
 * The texts, ranges and defaults are the table's; the enum types take
 * their values from the core's name lists.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include "gstlspfparams.h"

#define PROP_FLAGS (G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING | \
    G_PARAM_STATIC_STRINGS)

/**
 * gst_lspf_enum_register:
 * @type_name: the GType's name
 * @names: the values' names, ending in {NULL, NULL}
 * @values: (nullable): the value of each name; NULL: its index
 *
 * Registers an enum type whose value names are @names' descriptions and
 * whose nicks are their nicks.  The value array lives as long as the type.
 *
 * Returns: the type
 */
GType
gst_lspf_enum_register (const gchar * type_name, const LspfName * names,
    const gint * values)
{
  GEnumValue *v;
  guint i, n = 0;

  while (names[n].nick)
    n++;
  v = g_new0 (GEnumValue, n + 1);
  for (i = 0; i < n; i++) {
    v[i].value = values ? values[i] : (gint) i;
    v[i].value_name = names[i].desc;
    v[i].value_nick = names[i].nick;
  }
  return g_enum_register_static (type_name, v);
}

#define DEFINE_ENUM_TYPE(func, type_name, names)                        \
GType                                                                   \
func (void)                                                             \
{                                                                       \
  static GType type = 0;                                                \
                                                                        \
  if (g_once_init_enter (&type)) {                                      \
    GType t = gst_lspf_enum_register (type_name, names, NULL);          \
    g_once_init_leave (&type, t);                                       \
  }                                                                     \
  return type;                                                          \
}

DEFINE_ENUM_TYPE (gst_lspf_distance_get_type, "GstLspfTrackerDistance",
    lspf_measure_names);
DEFINE_ENUM_TYPE (gst_lspf_resampling_get_type, "GstLspfTrackerResampling",
    lspf_resampling_names);
DEFINE_ENUM_TYPE (gst_lspf_estimate_get_type, "GstLspfTrackerEstimate",
    lspf_estimate_names);

/* The enum type of a row, by its list of names. */
static GType
enum_type (const LspfParam * p)
{
  static const struct
  {
    const LspfName *names;
      GType (*get_type) (void);
  } types[] = {
    {lspf_measure_names, gst_lspf_distance_get_type},
    {lspf_resampling_names, gst_lspf_resampling_get_type},
    {lspf_estimate_names, gst_lspf_estimate_get_type},
  };
  guint i;

  for (i = 0; i < G_N_ELEMENTS (types); i++)
    if (types[i].names == p->names)
      return types[i].get_type ();
  g_assert_not_reached ();
  return G_TYPE_INVALID;
}

static GParamSpec *
param_spec (const LspfParam * p)
{
  switch (p->type) {
    case LSPF_PARAM_INT:
      return g_param_spec_int (p->name, p->nick, p->blurb, (gint) p->min,
          (gint) p->max, (gint) p->def, PROP_FLAGS);
    case LSPF_PARAM_DOUBLE:
      return g_param_spec_double (p->name, p->nick, p->blurb, p->min, p->max,
          p->def, PROP_FLAGS);
    case LSPF_PARAM_BOOLEAN:
      return g_param_spec_boolean (p->name, p->nick, p->blurb, p->def != 0,
          PROP_FLAGS);
    case LSPF_PARAM_UINT64:
      return g_param_spec_uint64 (p->name, p->nick, p->blurb, 0,
          G_MAXUINT64, (guint64) p->def, PROP_FLAGS);
    case LSPF_PARAM_ENUM:
      return g_param_spec_enum (p->name, p->nick, p->blurb, enum_type (p),
          (gint) p->def, PROP_FLAGS);
  }
  g_assert_not_reached ();
  return NULL;
}

/**
 * gst_lspf_params_install:
 * @klass: the element's class
 * @first_prop_id: the property id of the table's first row
 *
 * Installs one property per row of the parameter table, row i as
 * @first_prop_id + i, and marks the enum types as plugin API.
 */
void
gst_lspf_params_install (GObjectClass * klass, guint first_prop_id)
{
  const LspfParam *p;
  gint i, n;

  p = lspf_config_params (&n);
  for (i = 0; i < n; i++)
    g_object_class_install_property (klass, first_prop_id + i,
        param_spec (&p[i]));

  gst_type_mark_as_plugin_api (GST_TYPE_LSPF_DISTANCE, 0);
  gst_type_mark_as_plugin_api (GST_TYPE_LSPF_RESAMPLING, 0);
  gst_type_mark_as_plugin_api (GST_TYPE_LSPF_ESTIMATE, 0);
}

/* Row @index of the table, or NULL. */
static const LspfParam *
row (guint index)
{
  gint n;
  const LspfParam *p = lspf_config_params (&n);

  return index < (guint) n ? &p[index] : NULL;
}

/**
 * gst_lspf_params_set:
 * @cfg: the configuration to change
 * @index: the row
 * @value: the property's new value
 *
 * Returns: %FALSE when @index is not a row of the table.
 */
gboolean
gst_lspf_params_set (LspfConfig * cfg, guint index, const GValue * value)
{
  const LspfParam *p = row (index);
  void *f;

  if (!p)
    return FALSE;
  f = LSPF_PARAM_FIELD (cfg, p);
  if (p->type == LSPF_PARAM_DOUBLE) {
    *(double *) f = g_value_get_double (value);
  } else if (p->type == LSPF_PARAM_UINT64) {
    *(uint64_t *) f = g_value_get_uint64 (value);
  } else {
    /* Booleans and enums are int fields, as ints are. */
    gint (*get) (const GValue *) = p->type == LSPF_PARAM_ENUM ?
        g_value_get_enum : p->type == LSPF_PARAM_BOOLEAN ?
        g_value_get_boolean : g_value_get_int;

    *(int *) f = get (value);
  }
  return TRUE;
}

/**
 * gst_lspf_params_get:
 * @cfg: the configuration
 * @index: the row
 * @value: receives the property's value
 *
 * Returns: %FALSE when @index is not a row of the table.
 */
gboolean
gst_lspf_params_get (const LspfConfig * cfg, guint index, GValue * value)
{
  const LspfParam *p = row (index);
  const void *f;

  if (!p)
    return FALSE;
  f = LSPF_PARAM_FIELD (cfg, p);
  if (p->type == LSPF_PARAM_DOUBLE) {
    g_value_set_double (value, *(const double *) f);
  } else if (p->type == LSPF_PARAM_UINT64) {
    g_value_set_uint64 (value, *(const uint64_t *) f);
  } else {
    void (*set) (GValue *, gint) = p->type == LSPF_PARAM_ENUM ?
        g_value_set_enum : p->type == LSPF_PARAM_BOOLEAN ?
        g_value_set_boolean : g_value_set_int;

    set (value, *(const int *) f);
  }
  return TRUE;
}
