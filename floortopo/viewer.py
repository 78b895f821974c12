"""A map people look at: one self-contained HTML file (no external URL) with the plan, the map over
it in SVG, a room search, a screen-reader list of rooms, and routes between two picked rooms.

Every node is an SVG element with ``data-id`` (its node id) and an ``aria-label`` (its kind and
name); rooms can be picked by click or keyboard (Tab, then Enter). Routes: the page finds the
shortest path over the map's edges itself; for maps of up to ``MAX_PRECOMPUTED`` rooms the
spoken-style directions of every pair are computed here (:mod:`floortopo.navigation`) and
embedded, so the page shows them too.
"""

from __future__ import annotations

import base64
import html
import json

import numpy as np

from .errors import ConfigError

MAX_PRECOMPUTED = 60  # rooms; all-pairs directions grow with the square

_STYLE = """
body{margin:0;font:15px/1.4 system-ui,sans-serif;display:flex;height:100vh;background:#fff;color:#111}
#side{width:300px;overflow:auto;padding:10px;border-right:1px solid #999;box-sizing:border-box}
#stage{flex:1;overflow:auto;position:relative}
svg{transform-origin:0 0;display:block}
.edge{stroke-width:2;opacity:.8}.edge.indoor{stroke:#2878e6}.edge.branch{stroke:#e63232}.edge.trunk{stroke:#1eaa3c}
.edge.along{stroke:#c878c8;stroke-dasharray:4 4;opacity:.5}
.space{fill:#2878e6;fill-opacity:.12;stroke:#2878e6;stroke-width:1.5;cursor:pointer}
.space.corridor{fill:#999;stroke:#777}
.space.hit{fill:#ffd000;fill-opacity:.55;stroke:#a07000;stroke-width:4}
.space.picked{fill:#00b050;fill-opacity:.5;stroke:#006020;stroke-width:4}
.space:focus{outline:none;stroke:#000;stroke-width:5}
.door{fill:#e63232}.opening{fill:#fa9f1e}.intersection{fill:#1eaa3c}
#route{fill:none;stroke:#7800c8;stroke-width:7;stroke-linecap:round;stroke-linejoin:round}
body.contrast{background:#000;color:#ff0}
body.contrast #plan{opacity:.25}
body.contrast .space{fill:#000;fill-opacity:.4;stroke:#ff0;stroke-width:3}
body.contrast .space.hit,body.contrast .space.picked{fill:#0ff;fill-opacity:.7}
body.contrast .edge{stroke:#fff}body.contrast #route{stroke:#0ff;stroke-width:10}
body.contrast button,body.contrast input{background:#000;color:#ff0;border:2px solid #ff0}
ol,ul{padding-left:1.3em}li button{font:inherit;text-align:left;background:none;border:0;color:inherit;cursor:pointer;padding:2px}
li button:focus{outline:3px solid #06f}
"""

_SCRIPT = r"""
const MAP = JSON.parse(document.getElementById('mapdata').textContent);
const ROUTES = JSON.parse(document.getElementById('routes').textContent);
const byId = {}; MAP.nodes.forEach(n => byId[n.id] = n);
const spaces = [...document.querySelectorAll('.space')];
const norm = s => (s || '').toLowerCase().replace(/[\W_]+/g, '');
let picked = [], zoom = 1;
function say(text) { document.getElementById('status').textContent = text; }
function search(q) {
  const key = norm(q), hits = [];
  spaces.forEach(el => {
    const n = byId[el.dataset.id];
    const hit = key && (norm(n.name).includes(key) || norm(n.number).includes(key));
    el.classList.toggle('hit', !!hit);
    if (hit) hits.push(n);
  });
  say(key ? (hits.length ? hits.length + ' found: ' + hits.map(h => h.name || h.number).join(', ') : 'no room matches') : '');
}
function neighbours() {
  const g = {};
  MAP.edges.forEach(e => { (g[e.source] ||= []).push([e.target, e.length_px]); (g[e.target] ||= []).push([e.source, e.length_px]); });
  return g;
}
const GRAPH = neighbours();
function shortest(a, b) {
  const dist = {[a]: 0}, prev = {}, done = new Set();
  while (true) {
    let u = null, best = Infinity;
    for (const k in dist) if (!done.has(k) && dist[k] < best) { best = dist[k]; u = k; }
    if (u === null) return null;
    if (u === b) break;
    done.add(u);
    for (const [v, w] of GRAPH[u] || []) if (dist[u] + w < (dist[v] ?? Infinity)) { dist[v] = dist[u] + w; prev[v] = u; }
  }
  const path = [b]; while (path[0] !== a) path.unshift(prev[path[0]]);
  return {path, length: dist[b]};
}
function pick(id) {
  if (picked.length === 2) { picked.forEach(p => document.querySelector(`[data-id="${p}"].space`).classList.remove('picked')); picked = []; }
  picked.push(id);
  document.querySelector(`[data-id="${id}"].space`).classList.add('picked');
  const steps = document.getElementById('steps'); steps.innerHTML = '';
  document.getElementById('route').setAttribute('points', '');
  if (picked.length === 1) { say('From ' + label(id) + '. Pick the room to go to.'); return; }
  const r = shortest(picked[0], picked[1]);
  if (!r) { say('No route from ' + label(picked[0]) + ' to ' + label(picked[1]) + '.'); return; }
  document.getElementById('route').setAttribute('points', r.path.map(p => byId[p].x + ',' + byId[p].y).join(' '));
  const known = ROUTES[picked[0] + ' ' + picked[1]];
  const lines = known ? known.steps : r.path.filter(p => /^(door|room)/.test(p)).map(p => label(p));
  lines.forEach(t => { const li = document.createElement('li'); li.textContent = t; steps.appendChild(li); });
  const unit = MAP.scale ? ' metres' : ' pixels', scale = MAP.scale ? MAP.scale.m_per_px : 1;
  say('Route from ' + label(picked[0]) + ' to ' + label(picked[1]) + ', ' + Math.round(r.length * scale) + unit + '.');
}
function label(id) { const n = byId[id]; return n.name || (n.number ? 'room ' + n.number : id); }
spaces.forEach(el => {
  el.addEventListener('click', () => pick(el.dataset.id));
  el.addEventListener('keydown', ev => { if (ev.key === 'Enter' || ev.key === ' ') { ev.preventDefault(); pick(el.dataset.id); } });
});
document.querySelectorAll('#rooms button').forEach(b => b.addEventListener('click', () => pick(b.dataset.id)));
document.getElementById('q').addEventListener('input', ev => search(ev.target.value));
document.getElementById('contrast').addEventListener('click', () => document.body.classList.toggle('contrast'));
function setZoom(z) { zoom = Math.max(0.25, Math.min(6, z)); document.querySelector('svg').style.transform = 'scale(' + zoom + ')'; }
document.getElementById('zin').addEventListener('click', () => setZoom(zoom * 1.25));
document.getElementById('zout').addEventListener('click', () => setZoom(zoom / 1.25));
"""


def _image_uri(image: np.ndarray) -> str:
    import cv2

    ok, buf = cv2.imencode(".jpg", cv2.cvtColor(image, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, 85])
    if not ok:
        raise ConfigError("could not encode the plan image")
    return "data:image/jpeg;base64," + base64.b64encode(buf.tobytes()).decode("ascii")


def _aria(node: dict) -> str:
    kind = node["kind"]
    name = node.get("name") or (f"number {node['number']}" if node.get("number") else "unnamed")
    if kind in ("door", "opening"):
        return f"{node.get('type') or kind} joining {', '.join(node.get('rooms', []))}"
    if kind == "intersection":
        return f"corridor intersection {node['id']}"
    return f"{kind} {name}" + (f", number {node['number']}" if node.get("number") and node.get("name") else "")


def _precomputed(fmap) -> dict:
    from .navigation import NoRouteError, route

    rooms = [n["id"] for n in fmap.nodes_of("room")]
    if len(rooms) > MAX_PRECOMPUTED:
        return {}
    out = {}
    for a in rooms:
        for b in rooms:
            if a == b:
                continue
            try:
                r = route(fmap, a, b)
            except NoRouteError:
                continue
            out[f"{a} {b}"] = {"steps": [s.text for s in r.steps], "length": r.length}
    return out


def render_html(fmap, image: np.ndarray, *, title: str = "floortopo map") -> str:
    """The page's HTML for ``fmap`` drawn over ``image`` (the plan it was made from, same size)."""
    from .imageio import load_image

    image = load_image(image)
    if image.shape[:2] != (fmap.height, fmap.width):
        raise ConfigError(f"the image is {image.shape[1]}x{image.shape[0]} px but the map is of a "
                          f"{fmap.width}x{fmap.height} plan")
    esc = html.escape
    pos = {n["id"]: (n["x"], n["y"]) for n in fmap.nodes if "x" in n}
    parts = [f'<image id="plan" href="{_image_uri(image)}" x="0" y="0" width="{fmap.width}" height="{fmap.height}"/>']
    for e in fmap.edges:
        if e["source"] in pos and e["target"] in pos:
            (x1, y1), (x2, y2) = pos[e["source"]], pos[e["target"]]
            parts.append(f'<line class="edge {esc(e["kind"])}" x1="{x1}" y1="{y1}" x2="{x2}" y2="{y2}"/>')
    for n in fmap.nodes:
        attrs = f'data-id="{esc(n["id"])}" aria-label="{esc(_aria(n))}"'
        if n["kind"] in ("room", "corridor") and len(n.get("polygon", ())) >= 3:
            points = " ".join(f"{x},{y}" for x, y in n["polygon"])
            parts.append(f'<polygon class="space {n["kind"]}" {attrs} role="button" tabindex="0" points="{points}">'
                         f'<title>{esc(n.get("name") or n["id"])}</title></polygon>')
        elif "x" in n:
            r = {"door": 5, "opening": 4, "intersection": 5}.get(n["kind"], 6)
            parts.append(f'<circle class="{n["kind"]}" {attrs} role="img" cx="{n["x"]}" cy="{n["y"]}" r="{r}"/>')
    parts.append('<polyline id="route" points=""/>')
    rooms = sorted((n for n in fmap.nodes if n["kind"] in ("room", "corridor")),
                   key=lambda n: (n.get("name") is None, str(n.get("name") or n.get("number") or n["id"])))
    items = "".join(f'<li><button data-id="{esc(n["id"])}">{esc(n.get("name") or "unnamed " + n["kind"])}'
                    f'{" (" + esc(str(n["number"])) + ")" if n.get("number") else ""}</button></li>' for n in rooms)
    doc = {"nodes": [{k: n.get(k) for k in ("id", "kind", "x", "y", "name", "number")} for n in fmap.nodes if "x" in n],
           "edges": [{"source": e["source"], "target": e["target"], "length_px": e.get("length_px", 0)}
                     for e in fmap.edges], "scale": fmap.scale}
    warnings = "".join(f"<li>{esc(w.get('message', ''))}</li>" for w in fmap.meta.get("warnings", []))
    alert = f'<div role="alert"><h2 style="font-size:1em">This map may be wrong</h2><ul>{warnings}</ul></div>' \
        if warnings else ""
    data = json.dumps(doc).replace("</", "<\\/")
    routes = json.dumps(_precomputed(fmap)).replace("</", "<\\/")
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{esc(title)}</title>
<meta name="viewport" content="width=device-width, initial-scale=1"><style>{_STYLE}</style></head>
<body><nav id="side" aria-label="Rooms and routes">
<h1 style="font-size:1.2em">{esc(title)}</h1>
{alert}<label for="q">Find a room</label><br><input id="q" type="search" autocomplete="off" style="width:95%">
<p><button id="contrast">High contrast</button> <button id="zin" aria-label="Zoom in">+</button>
<button id="zout" aria-label="Zoom out">&minus;</button></p>
<p id="status" role="status" aria-live="polite"></p>
<h2 style="font-size:1em">Route</h2><p>Pick two rooms, on the plan or in the list.</p><ol id="steps"></ol>
<h2 style="font-size:1em">Rooms ({len(rooms)})</h2><ul id="rooms">{items}</ul></nav>
<main id="stage"><svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {fmap.width} {fmap.height}" width="{fmap.width}"
 height="{fmap.height}" role="group" aria-label="The floor plan with its map">{''.join(parts)}</svg></main>
<script id="mapdata" type="application/json">{data}</script>
<script id="routes" type="application/json">{routes}</script>
<script>{_SCRIPT}</script></body></html>
"""


def write_html(fmap, image, path, *, title: str | None = None) -> None:
    from pathlib import Path

    from .imageio import write_atomic

    path = Path(path)
    if path.suffix.lower() not in (".html", ".htm"):
        raise ConfigError(f"the viewer writes an .html file, got {str(path)!r}")
    write_atomic(path, render_html(fmap, image, title=title or path.stem).encode("utf-8"))
