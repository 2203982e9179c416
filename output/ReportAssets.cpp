#include "output/ReportAssets.hpp"

#include <string>

namespace flexlink {

const char* report_page_head() {
  return R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>flexlink report: {0}</title>
<style>
body {{ font-family: sans-serif; margin: 1.5em auto; max-width: 1340px; color: #222; }}
h1 {{ font-size: 1.5em; }} h2 {{ font-size: 1.2em; margin-top: 1.6em; border-bottom: 1px solid #ccc; }}
table.summary td {{ padding: 2px 12px 2px 0; }} table.summary td:first-child {{ color: #555; }}
.plots {{ display: flex; flex-wrap: wrap; gap: 8px; }}
svg.plot {{ background: #fff; }}
svg .frame {{ fill: none; stroke: #444; }} svg .grid {{ stroke: #e4e4e4; }} svg .zero {{ stroke: #999; }}
svg .tick, svg .legend {{ font-size: 11px; }} svg .label {{ font-size: 12px; }} svg .title {{ font-size: 13px; font-weight: bold; }}
#anim {{ border: 1px solid #ccc; background: #fcfcfc; }}
.note {{ color: #555; font-size: 0.9em; }}
.animation-only section:not(#animation), .animation-only table.summary, .animation-only p.note {{ display: none; }}
</style></head>
<body>
<h1>flexlink report: {0}</h1>
<table class="summary">
)";
}

std::string report_script(std::string_view draw_more) {
  std::string script = R"JS(
(function () {
  const D = FLEXLINK, n = D.frames.length;
  const chords = document.querySelectorAll('#anim-links line.chord');
  const flexes = document.querySelectorAll('#anim-links polyline.flex');
  const hinges = document.querySelectorAll('#anim-links circle.hinge');
  const blocks = document.querySelectorAll('#anim-links rect.block');
  const plates = document.querySelectorAll('#anim-links polygon.plate');
  const clock = document.getElementById('clock'), scrub = document.getElementById('scrub');
  const play = document.getElementById('play');
  function draw(i) {
    const f = D.frames[i];
    D.links.forEach(function (l, k) {
      const [ox, oy, th, v] = f[2 + k];
      const c = Math.cos(th), s = Math.sin(th);
      const ch = chords[k];
      ch.setAttribute('x1', ox); ch.setAttribute('y1', oy);
      ch.setAttribute('x2', ox + l.length * c); ch.setAttribute('y2', oy + l.length * s);
      const pts = [ox + ',' + oy];
      for (let j = 0; j < l.x.length; ++j) {
        const d = D.factor * v[j];
        pts.push((ox + l.x[j] * c - d * s) + ',' + (oy + l.x[j] * s + d * c));
      }
      pts.push((ox + l.length * c) + ',' + (oy + l.length * s));
      flexes[k].setAttribute('points', pts.join(' '));
      hinges[2 * k].setAttribute('cx', ox); hinges[2 * k].setAttribute('cy', oy);
      hinges[2 * k + 1].setAttribute('cx', ox + l.length * c); hinges[2 * k + 1].setAttribute('cy', oy + l.length * s);
    });
    D.blocks.forEach(function (b, i) {
      const [k, end, along, angle] = b;
      const [ox, oy, th] = f[2 + k];
      const L = end ? D.links[k].length : 0;
      const x = ox + L * Math.cos(th), y = oy + L * Math.sin(th);
      const a = (along >= 0 ? f[2 + along][2] + angle : angle) * 180 / Math.PI;
      blocks[i].setAttribute('transform', 'translate(' + x + ' ' + y + ') rotate(' + a + ')');
    });
    D.plates.forEach(function (outline, i) {  // a rigid body: the polygon of its points, moved by its pose
      const [x, y, th] = f[2 + D.links.length + i];
      const c = Math.cos(th), s = Math.sin(th), pts = [];
      for (let j = 0; j + 1 < outline.length; j += 2)
        pts.push((x + c * outline[j] - s * outline[j + 1]) + ',' + (y + s * outline[j] + c * outline[j + 1]));
      plates[i].setAttribute('points', pts.join(' '));
    });
)JS";
  script += draw_more;
  script += R"JS(    let angle = (f[1] % 360 + 360) % 360;  // written in [0, 360); shown to 0.1 deg, 359.96 as 0.0
    if (angle >= 359.95) angle = 0;
    clock.textContent = 't = ' + f[0].toFixed(3) + ' s, crank angle ' + angle.toFixed(1) + ' deg';
    scrub.value = i;
  }
  if (n === 0) { document.body.dataset.animation = 'empty'; return; }
  let playing = true, pos = 0, last = null;
  play.addEventListener('click', function () { playing = !playing; play.textContent = playing ? 'pause' : 'play'; });
  scrub.addEventListener('input', function () { playing = false; play.textContent = 'play'; pos = +scrub.value; draw(pos); });
  function tick(ts) {
    if (playing) {
      if (last !== null) { pos += (ts - last) / 1000 * n / D.seconds; if (pos >= n) pos = 0; }
      last = ts;
      draw(Math.floor(pos));
    } else {
      last = null;
    }
    requestAnimationFrame(tick);
  }
  // report.html#t=1.5 opens paused at the frame nearest t = 1.5 s; #animation-only hides the plots.
  if (location.hash.indexOf('animation-only') >= 0) document.body.classList.add('animation-only');
  const m = /t=([0-9.eE+-]+)/.exec(location.hash);
  if (m) {
    let best = 0;
    for (let i = 0; i < n; ++i) if (Math.abs(D.frames[i][0] - m[1]) < Math.abs(D.frames[best][0] - m[1])) best = i;
    pos = best; playing = false; play.textContent = 'play';
  }
  draw(Math.floor(pos));
  document.body.dataset.animation = 'ready';
  document.body.dataset.frames = String(n);
  requestAnimationFrame(tick);
})();
</script>
</section>
</body></html>
)JS";
  return script;
}

}  // namespace flexlink
