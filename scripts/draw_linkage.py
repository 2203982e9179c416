#!/usr/bin/python3
"""Draws a `type: linkage` scene as drawn at t = 0 (its points) into an SVG: links as lines
(flexible: coloured, rigid: grey), rigid bodies as shaded polygons, blocks as squares, ground
pivots as triangles, ground guides as dashed lines; every point and member labelled.

    /usr/bin/python3 scripts/draw_linkage.py input/watt_sixbar.yaml docs/watt_sixbar.svg
"""
import sys

import yaml


def main(scene_file, out_file, box=(640, 480)):
    with open(scene_file) as f:
        mech = yaml.safe_load(f)["mechanism"]
    if mech.get("type") != "linkage":
        sys.exit(f"{scene_file}: not a type: linkage scene")
    pts = {k: (float(v[0]), float(v[1])) for k, v in mech["points"].items()}
    xs = [p[0] for p in pts.values()]
    ys = [p[1] for p in pts.values()]
    span = max(max(xs) - min(xs), max(ys) - min(ys)) or 1.0
    margin = 0.12 * span
    x0, y1 = min(xs) - margin, max(ys) + margin
    wx, hy = max(xs) - min(xs) + 2 * margin, max(ys) - min(ys) + 2 * margin
    scale = min(box[0] / wx, box[1] / hy)
    width, height = wx * scale, hy * scale + 20  # room for the caption

    def at(name):
        x, y = pts[name]
        return (x - x0) * scale, (y1 - y) * scale

    colours = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2"]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0f}" height="{height:.0f}" '
           f'viewBox="0 0 {width:.0f} {height:.0f}" font-family="sans-serif" font-size="12">',
           f'<rect width="{width:.0f}" height="{height:.0f}" fill="#fff"/>']
    for j in mech["joints"].values():
        if j["type"] == "prismatic" and j["links"][0] == "ground":
            (ax, ay), (bx, by) = at(j["line"][0]), at(j["line"][1])
            dx, dy = bx - ax, by - ay
            n = (dx * dx + dy * dy) ** 0.5
            ux, uy = dx / n * width, dy / n * width
            out.append(f'<line x1="{ax - ux:.1f}" y1="{ay - uy:.1f}" x2="{ax + ux:.1f}" y2="{ay + uy:.1f}" '
                       'stroke="#888" stroke-dasharray="6 4"/>')
    k = 0
    for name, link in mech["links"].items():
        members = [at(p) for p in link["points"]]
        cx = sum(p[0] for p in members) / len(members)
        cy = sum(p[1] for p in members) / len(members)
        if len(members) >= 3:
            poly = " ".join(f"{x:.1f},{y:.1f}" for x, y in members)
            out.append(f'<polygon points="{poly}" fill="#cfd8e3" stroke="#456" stroke-width="2"/>')
        else:
            rigid = link.get("rigid", False)
            colour = "#888" if rigid else colours[k % len(colours)]
            k += 0 if rigid else 1
            (ax, ay), (bx, by) = members
            out.append(f'<line x1="{ax:.1f}" y1="{ay:.1f}" x2="{bx:.1f}" y2="{by:.1f}" stroke="{colour}" '
                       'stroke-width="5" stroke-linecap="round"/>')
        out.append(f'<text x="{cx + 6:.1f}" y="{cy - 6:.1f}" fill="#222" font-style="italic">{name}</text>')
    for name, block in (mech.get("blocks") or {}).items():
        x, y = at(block["at"])
        out.append(f'<rect x="{x - 9:.1f}" y="{y - 7:.1f}" width="18" height="14" fill="#e8c36a" stroke="#654"/>')
        out.append(f'<text x="{x + 11:.1f}" y="{y + 16:.1f}" fill="#654" font-style="italic">{name}</text>')
    grounded = {j.get("at", n) for n, j in mech["joints"].items()
                if j["type"] == "revolute" and "ground" in j["links"]}
    for name in pts:
        used = any(name in l["points"] for l in mech["links"].values()) or name in grounded
        if not used:
            continue
        x, y = at(name)
        if name in grounded:
            out.append(f'<path d="M{x:.1f},{y:.1f} l-9,15 h18 z" fill="#bbb" stroke="#333"/>')
        out.append(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="5" fill="#fff" stroke="#222" stroke-width="2"/>')
        out.append(f'<text x="{x + 8:.1f}" y="{y + 4:.1f}" font-weight="bold">{name}</text>')
    drive = mech["driven_joint"]
    out.append(f'<text x="8" y="{height - 8:.0f}" fill="#444">{scene_file.split("/")[-1]}, t = 0, '
               f'driven {drive}; colour = flexible</text>')
    out.append("</svg>\n")
    with open(out_file, "w") as f:
        f.write("\n".join(out))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
