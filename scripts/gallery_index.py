#!/usr/bin/env python3
"""Writes DIR/index.html from the gallery's NN_name.png + NN_name.json (title, caption, numbers)."""
import html
import json
import pathlib
import sys

out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out/gallery")
items = []
for meta in sorted(out.glob("[0-9][0-9]_*.json")):
    d = json.loads(meta.read_text())
    png = meta.with_suffix(".png").name
    rows = "".join(f"<tr><td>{html.escape(k)}</td><td>{html.escape(v)}</td></tr>" for k, v in d["numbers"].items())
    log = meta.with_suffix(".log")
    checks = html.escape(log.read_text()) if log.exists() else ""
    items.append(f"""<section id="{meta.stem}"><h2>{html.escape(meta.stem[:2])}. {html.escape(d["title"])}</h2>
<img src="{png}" alt="{html.escape(d["title"])}"><p>{html.escape(d["caption"])}</p>
<table>{rows}</table><pre>{checks}</pre></section>""")
page = f"""<!doctype html><html><head><meta charset="utf-8"><title>wrinkle gallery</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:2em auto;background:#111;color:#ddd}}
img{{max-width:100%}} table{{border-collapse:collapse}} td{{border:1px solid #444;padding:2px 8px}}
pre{{color:#8c8;font-size:85%}} section{{margin-bottom:3em}}</style></head><body>
<h1>wrinkle — example gallery</h1><p>Rendered by <code>scripts/demo</code>; each example checks what it shows
(the checks below each image; the test suite runs them too).</p>
{"".join(items)}</body></html>
"""
(out / "index.html").write_text(page)
print(f"{len(items)} examples in {out / 'index.html'}")
