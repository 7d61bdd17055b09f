#!/usr/bin/python3
"""Writes the lspftracker element's reference page from the element itself.

Properties (type, range, default, flags, blurb), signals (with argument
types), pad templates (with caps) and enum types come from GStreamer's and
GObject's introspection of the built plugin, as GStreamer's
gst_plugins_cache.json is made; the bus message's and the ROI meta's fields,
which introspection cannot see, from tools/element-doc.json beside this
script.

  /usr/bin/python3 tools/gen-element-doc.py [--build build]
      [--output docs/element-reference.md] [--check FILE]

With --check FILE, also compares the page written with FILE and exits 1 with
a diff when they differ (the meson test "element-reference" does this).
Only the plugin in BUILD/gst is loaded (no system plugins, a registry of its
own), so an installed copy cannot stand in for the build.
"""
import argparse
import difflib
import json
import os
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REGEN = "/usr/bin/python3 tools/gen-element-doc.py --build build"

# Limits printed by name, as the C sources write them.
LIMITS = {
    2147483647: "G_MAXINT", -2147483648: "G_MININT",
    4294967295: "G_MAXUINT", 9223372036854775807: "G_MAXINT64",
    -9223372036854775808: "G_MININT64", 18446744073709551615: "G_MAXUINT64",
}


def setup_env(build):
    os.environ["GST_PLUGIN_PATH_1_0"] = os.path.join(build, "gst")
    os.environ["GST_PLUGIN_PATH"] = os.path.join(build, "gst")
    os.environ["GST_PLUGIN_SYSTEM_PATH_1_0"] = ""
    tmp = tempfile.mkdtemp(prefix="lspf-doc-")
    os.environ["GST_REGISTRY_1_0"] = os.path.join(tmp, "registry.bin")
    return tmp


def num(v, hexa=False):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        if hexa:
            return f"0x{v:08x}"
        return LIMITS.get(v, str(v))
    if isinstance(v, float):
        if abs(v) >= 1.7e308:
            return "G_MAXDOUBLE" if v > 0 else "-G_MAXDOUBLE"
        return f"{v:g}"
    return str(v)


def flags_text(Gst, GObject, f):
    out = []
    for bit, name in ((GObject.ParamFlags.READABLE, "readable"),
                      (GObject.ParamFlags.WRITABLE, "writable"),
                      (GObject.ParamFlags.CONSTRUCT_ONLY, "construct-only"),
                      (Gst.PARAM_CONTROLLABLE, "controllable")):
        if int(f) & int(bit):
            out.append(name)
    if int(f) & int(GObject.ParamFlags.WRITABLE):
        for bit, name in ((Gst.PARAM_MUTABLE_PLAYING, "playing"),
                          (Gst.PARAM_MUTABLE_PAUSED, "paused"),
                          (Gst.PARAM_MUTABLE_READY, "ready")):
            if int(f) & int(bit):
                out.append(f"changeable in {name}")
                break
        else:
            out.append("changeable in null")
    return ", ".join(out)


def enum_values(gtype):
    return [(v, e.value_nick, e.value_name)
            for v, e in sorted(gtype.pytype.__enum_values__.items())]


def flag_values(gtype):
    return sorted((int(v), f.first_value_nick, f.first_value_name)
                  for v, f in gtype.pytype.__flags_values__.items())


def describe_property(Gst, GObject, p, enums):
    t = p.value_type
    fund = t.fundamental
    rng, default = "", ""
    tname = t.name
    if fund == GObject.TYPE_ENUM:
        enums.setdefault(t.name, t)
        e = p.default_value
        default = e.value_nick if hasattr(e, "value_nick") else str(e)
        rng = f"enum `{t.name}`"
    elif fund == GObject.TYPE_FLAGS:
        enums.setdefault(t.name, t)
        default = num(int(p.default_value), True)
        rng = f"flags `{t.name}`"
    elif fund == GObject.TYPE_BOOLEAN:
        default = num(bool(p.default_value))
        rng = "true, false"
    elif fund == GObject.TYPE_STRING:
        default = "NULL" if p.default_value is None else f'"{p.default_value}"'
    elif fund in (GObject.TYPE_INT, GObject.TYPE_UINT, GObject.TYPE_INT64,
                  GObject.TYPE_UINT64, GObject.TYPE_LONG, GObject.TYPE_ULONG,
                  GObject.TYPE_DOUBLE, GObject.TYPE_FLOAT, GObject.TYPE_CHAR,
                  GObject.TYPE_UCHAR):
        hexa = "color" in p.name
        rng = f"{num(p.minimum, hexa)} – {num(p.maximum, hexa)}"
        default = num(p.default_value, hexa)
    elif hasattr(p, "default_value"):
        default = str(p.default_value)
    return tname, rng, default


def md_escape(s):
    return (s or "").replace("|", "\\|").replace("\n", " ")


def generate(Gst, GObject, extra):
    name = extra["element"]
    factory = Gst.ElementFactory.find(name)
    if factory is None:
        sys.exit(f"error: element {name} not found (is the build's "
                 "plugin built?)")
    plugin = factory.get_plugin()
    el = factory.create(None)
    gtype = el.__gtype__
    out = []
    w = out.append
    w(f"# `{name}` reference\n")
    w("Generated from the element's own introspection by "
      "`tools/gen-element-doc.py` (and `tools/element-doc.json` for the "
      "message and meta fields); do not edit by hand.  Regenerate after "
      f"changing the element: `{REGEN}`.  The `element-reference` test "
      "fails when this page and the built element disagree.  Prose, "
      "examples and the reasons behind the defaults: "
      "[element.md](element.md).\n")

    w("## Factory\n")
    w("| key | value |\n|---|---|")
    for k in ("long-name", "klass", "description", "author"):
        w(f"| {k} | {md_escape(factory.get_metadata(k))} |")
    w(f"| rank | {factory.get_rank()} |")
    w(f"| plugin | `{plugin.get_name()}` ({md_escape(plugin.get_description())}) |")
    w(f"| license | {plugin.get_license()} |")
    w(f"| source module | {plugin.get_source()} |")
    chain, t = [], gtype
    while t and t.name != "GObject" and t.name != "invalid":
        chain.append(t.name)
        t = t.parent
    chain.append("GObject")
    w(f"| hierarchy | {' → '.join(reversed(chain))} |")
    ifaces = sorted(i.name for i in gtype.interfaces)
    w(f"| interfaces | {', '.join(ifaces) if ifaces else 'none'} |\n")

    w("## Pad templates\n")
    for tpl in sorted(factory.get_static_pad_templates(),
                      key=lambda s: s.name_template):
        direction = tpl.direction.value_nick
        presence = tpl.presence.value_nick
        caps = tpl.get_caps()
        w(f"### `{tpl.name_template}` ({direction}, {presence})\n")
        w("```")
        for i in range(caps.get_size()):
            s = caps.get_structure(i)
            feats = caps.get_features(i)
            fstr = ""
            if feats and not feats.is_any() and feats.to_string() != \
                    "memory:SystemMemory":
                fstr = f"({feats.to_string()})"
            w(f"{s.get_name()}{fstr}")
            for f in range(s.n_fields()):
                fn = s.nth_field_name(f)
                val = s.to_string().split(f"{fn}=", 1)[1]
                # the field's text up to the next top-level ", "
                depth, end = 0, len(val)
                for j, ch in enumerate(val):
                    if ch in "{[(":
                        depth += 1
                    elif ch in "}])":
                        depth -= 1
                    elif ch == "," and depth == 0:
                        end = j
                        break
                w(f"    {fn}: {val[:end].rstrip(';').strip()}")
        w("```\n")

    w("## Properties\n")
    w("Own properties (inherited ones, from the base classes: "
      + ", ".join(sorted(f"`{p.name}`" for p in el.list_properties()
                         if p.owner_type != gtype)) + ").\n")
    w("| property | type | range / values | default | flags | blurb |")
    w("|---|---|---|---|---|---|")
    enums = {}
    for p in sorted(el.list_properties(), key=lambda p: p.name):
        if p.owner_type != gtype:
            continue
        tname, rng, default = describe_property(Gst, GObject, p, enums)
        w(f"| `{p.name}` | {tname} | {rng} | {md_escape(default)} | "
          f"{flags_text(Gst, GObject, p.flags)} | {md_escape(p.blurb)} |")
    w("")

    if enums:
        w("## Enum and flags types\n")
        for tn in sorted(enums):
            t = enums[tn]
            w(f"### `{tn}`\n")
            w("| value | nick | name |\n|---:|---|---|")
            vals = (flag_values(t) if t.fundamental == GObject.TYPE_FLAGS
                    else enum_values(t))
            for v, nick, vname in vals:
                w(f"| {v} | `{nick}` | {md_escape(vname)} |")
            w("")

    w("## Signals\n")
    ids = sorted(GObject.signal_list_ids(gtype),
                 key=lambda i: GObject.signal_name(i))
    if not ids:
        w("None.\n")
    else:
        w("| signal | kind | returns | arguments |\n|---|---|---|---|")
        for sid in ids:
            q = GObject.signal_query(sid)
            kind = ("action" if int(q.signal_flags) &
                    int(GObject.SignalFlags.ACTION) else "signal")
            args = [f"{gtype.name} *element"] + [
                f"{t.name} arg{i}" for i, t in enumerate(q.param_types)]
            w(f"| `{q.signal_name}` | {kind} | {q.return_type.name} | "
              f"{', '.join(args)} |")
        w("")

    msg = extra["message"]
    w("## Bus message\n")
    w(f"`GST_MESSAGE_ELEMENT` whose structure is named `{msg['name']}`.  "
      f"{msg['when']}\n")
    w("| field | type | meaning |\n|---|---|---|")
    for f, t, m in msg["fields"]:
        w(f"| `{f}` | {t} | {md_escape(m)} |")
    w("")
    meta = extra["meta"]
    w("## Buffer meta\n")
    w(f"`{meta['api']}` with roi type `{meta['roi_type']}` (or that of "
      "the upstream meta a target came from).  "
      f"{meta['when']}\n")
    for par in meta["params"]:
        w(f"Parameter structure `{par['name']}`:\n")
        w("| field | type | meaning |\n|---|---|---|")
        for f, t, m in par["fields"]:
            w(f"| `{f}` | {t} | {md_escape(m)} |")
        w("")
    return "\n".join(out).rstrip() + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--output",
                    default=os.path.join(ROOT, "docs", "element-reference.md"))
    ap.add_argument("--extra",
                    default=os.path.join(ROOT, "tools", "element-doc.json"))
    ap.add_argument("--check", metavar="FILE",
                    help="exit 1 when FILE differs from the page written")
    args = ap.parse_args()

    setup_env(os.path.abspath(args.build))
    import gi
    gi.require_version("Gst", "1.0")
    from gi.repository import GObject, Gst
    Gst.init(None)
    with open(args.extra) as f:
        extra = json.load(f)
    page = generate(Gst, GObject, extra)
    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
    with open(args.output, "w") as f:
        f.write(page)
    print("wrote", args.output)
    if args.check:
        with open(args.check) as f:
            old = f.read()
        if old != page:
            sys.stdout.writelines(difflib.unified_diff(
                old.splitlines(True), page.splitlines(True),
                args.check, args.output))
            print(f"\nFAIL: {args.check} does not describe the built "
                  f"element.  Regenerate it from the project's root with\n"
                  f"    {REGEN}\n(another build folder: --build DIR) and "
                  "commit it.")
            return 1
        print(f"{args.check} matches the built element")
    return 0


if __name__ == "__main__":
    sys.exit(main())
