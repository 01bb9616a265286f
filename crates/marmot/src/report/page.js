// The report's script: draws the timed words embedded as JSON in
// #words-data (report/word_timeline.rs's Word), one mark per letter over
// a time axis labelled at round steps, and
// the run embedded in #animation-data (report/animation.rs) with a time
// slider and play/pause, its time cursor on the words too.
(function () {
  'use strict';
  const NS = 'http://www.w3.org/2000/svg';
  const node = (tag, attrs, parent) => {
    const e = document.createElementNS(NS, tag);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  };
  const html = (tag, attrs, parent) => {
    const e = document.createElement(tag);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  };
  const parsed = (id) => {
    const e = document.getElementById(id);
    return e ? JSON.parse(e.textContent) : null;
  };
  const words = parsed('words-data') || [];
  const A = parsed('animation-data');
  const animated = A && A.frames.length > 0;

  // The timed words: one row each, one mark per letter, over the span of
  // the words and of the run.
  const starts = words.map((w) => (w.letters.length ? w.letters[0].t : w.end));
  const t0 = Math.min(...starts, ...(animated ? [A.frames[0].t] : []));
  const t1 = Math.max(...words.map((w) => w.end), ...(animated ? [A.frames[A.frames.length - 1].t] : []));
  const W = 1000, left = 10, right = 990, row = 46;
  const tx = (t) => left + (t1 > t0 ? (t - t0) / (t1 - t0) : 0) * (right - left);
  // The time axis under the words: ticks at multiples of a round step
  // (1, 2 or 5 times a power of ten) giving at most 8 intervals, each
  // labelled with its time.
  const ticks = () => {
    if (!(t1 > t0)) return [t0];
    const raw = (t1 - t0) / 8;
    const p = 10 ** Math.floor(Math.log10(raw));
    const step = [1, 2, 5, 10].map((m) => m * p).find((s) => s >= raw * (1 - 1e-9));
    const digits = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
    const out = [];
    for (let k = Math.ceil(t0 / step - 1e-9); k * step <= t1 + step * 1e-9 && out.length < 20; k++) {
      out.push([k * step, (k * step).toFixed(digits)]);
    }
    return out;
  };
  const axis = 26;
  let cursor = null;
  if (words.length > 0) {
    const height = row * words.length + 20 + axis;
    const strip = node('svg', { class: 'words', id: 'words', viewBox: `0 0 ${W} ${height}` }, document.getElementById('word-strip'));
    words.forEach((w, i) => {
      const y = row * i + 34;
      const g = node('g', { class: 'word' }, strip);
      const label = node('text', { x: left, y: y - 14, 'font-size': 13, fill: '#222', class: 'verdict' }, g);
      label.textContent = `${w.name}: ${w.formula} — ${w.verdict}` + (w.truncated ? ' (first letters only)' : '');
      node('line', { x1: tx(w.letters.length ? w.letters[0].t : w.end), x2: tx(w.end), y1: y, y2: y, stroke: '#999' }, g);
      for (const l of w.letters) {
        const m = node('line', { class: 'letter', x1: tx(l.t), x2: tx(l.t), y1: y - 6, y2: y + 6, stroke: l.props.length ? '#1f77b4' : '#999', 'stroke-width': 2 }, g);
        node('title', {}, m).textContent = `t = ${l.t}: {${l.props.join(', ')}}`;
      }
    });
    const base = row * words.length + 14;
    const g = node('g', { class: 'axis' }, strip);
    node('line', { x1: left, x2: right, y1: base, y2: base, stroke: '#444' }, g);
    for (const [t, label] of ticks()) {
      node('line', { x1: tx(t), x2: tx(t), y1: base, y2: base + 5, stroke: '#444' }, g);
      const text = node('text', { class: 'tick', x: tx(t), y: base + 18, 'font-size': 11, 'text-anchor': 'middle', fill: '#333' }, g);
      text.textContent = label;
    }
    if (animated) cursor = node('line', { y1: 0, y2: base, stroke: '#d62728', 'stroke-width': 1.5 }, strip);
  }
  if (!animated) return;

  const [[x0, x1], [y0, y1]] = A.view;
  const size = Math.max(x1 - x0, y1 - y0);
  const flip = (y) => y0 + y1 - y;
  const pts = (list) => list.map((p) => p[0] + ',' + flip(p[1])).join(' ');
  const player = document.getElementById('player');

  const controls = html('div', { class: 'controls' }, player);
  const play = html('button', { id: 'play', type: 'button' }, controls);
  play.textContent = 'Play';
  const slider = html('input', { id: 'slider', type: 'range', min: 0, max: A.frames.length - 1, value: 0, step: 1 }, controls);
  const clock = html('span', { class: 'time', id: 'time' }, controls);

  // One unit is as long on both axes: the view box is in the plane's units.
  const map = node('svg', { class: 'map', id: 'map', viewBox: [x0, y0, x1 - x0, y1 - y0].join(' '), preserveAspectRatio: 'xMidYMid meet' }, player);
  const thin = { 'vector-effect': 'non-scaling-stroke' };
  for (const r of A.regions) {
    const fill = r.unsafe_region ? '#f4bebe' : '#d7d7d7';
    let cx, cy;
    if (r.shape.disc) {
      const d = r.shape.disc;
      [cx, cy] = [d.centre[0], flip(d.centre[1])];
      node('circle', Object.assign({ cx, cy, r: d.radius, fill, stroke: '#6e6e6e', 'stroke-width': 1 }, thin), map);
    } else {
      const b = r.shape.box;
      node('rect', Object.assign({ x: b.lo[0], y: flip(b.hi[1]), width: b.hi[0] - b.lo[0], height: b.hi[1] - b.lo[1], fill: r.name ? fill : 'none', 'fill-opacity': 0.8, stroke: '#888', 'stroke-width': 1 }, thin), map);
      [cx, cy] = [(b.lo[0] + b.hi[0]) / 2, flip((b.lo[1] + b.hi[1]) / 2)];
    }
    if (r.name) {
      const t = node('text', { x: cx, y: cy, 'font-size': size * 0.025, 'text-anchor': 'middle', 'dominant-baseline': 'middle', fill: '#333' }, map);
      t.textContent = r.name;
    }
  }
  const layer = () => node('g', {}, map);
  const [trails, links, tubes, balls, predicted, marks] = [layer(), layer(), layer(), layer(), layer(), layer()];
  const cross = size * 0.012;
  const robots = A.robots.map((r) => {
    if (r.target) {
      const [tx, ty] = [r.target[0], flip(r.target[1])];
      node('path', Object.assign({ d: `M${tx - cross},${ty - cross}L${tx + cross},${ty + cross}M${tx - cross},${ty + cross}L${tx + cross},${ty - cross}`, stroke: r.colour, 'stroke-width': 3 }, thin), marks);
    }
    return {
      trail: node('polyline', Object.assign({ fill: 'none', stroke: r.colour, 'stroke-width': 2 }, thin), trails),
      tube: r.tube ? node('circle', Object.assign({ r: r.tube, fill: 'none', stroke: r.colour, 'stroke-width': 1.5, 'stroke-dasharray': '4 3' }, thin), tubes) : null,
      ball: r.radius > 0 ? node('circle', Object.assign({ r: r.radius, fill: r.colour, 'fill-opacity': 0.2, stroke: r.colour, 'stroke-width': 1.5 }, thin), balls) : null,
      predicted: node('polyline', Object.assign({ fill: 'none', stroke: r.colour, 'stroke-width': 1, 'stroke-dasharray': '2 2' }, thin), predicted),
      mark: node('circle', Object.assign({ r: size * 0.012, fill: r.colour, stroke: '#fff', 'stroke-width': 1, class: 'robot' }, thin), marks),
    };
  });
  const legend = html('div', { class: 'legend' }, player);
  for (const r of A.robots) {
    const item = html('span', {}, legend);
    html('span', { class: 'swatch', style: 'background:' + r.colour }, item);
    item.appendChild(document.createTextNode(r.name + (r.tube ? ' (dashed: tube)' : '')));
  }

  // Enough decimals that consecutive frames show different times (runs
  // of milliseconds too), at least two.
  const span = A.frames[A.frames.length - 1].t - A.frames[0].t;
  const spacing = span / Math.max(1, A.frames.length - 1);
  const decimals = spacing > 0 ? Math.min(9, Math.max(2, Math.ceil(-Math.log10(spacing)) + 1)) : 2;

  function show(k) {
    const f = A.frames[k];
    clock.textContent = 't = ' + f.t.toFixed(decimals) + ' s';
    robots.forEach((r, i) => {
      const p = f.positions[i];
      if (!p) return;
      const [x, y] = [p[0], flip(p[1])];
      r.mark.setAttribute('cx', x);
      r.mark.setAttribute('cy', y);
      if (r.ball) { r.ball.setAttribute('cx', x); r.ball.setAttribute('cy', y); }
      const c = f.nominal[i];
      if (r.tube && c) { r.tube.setAttribute('cx', c[0]); r.tube.setAttribute('cy', flip(c[1])); }
      r.predicted.setAttribute('points', f.predicted[i] ? pts(f.predicted[i]) : '');
      r.trail.setAttribute('points', pts(A.frames.slice(0, k + 1).map((g) => g.positions[i]).filter(Boolean)));
    });
    links.replaceChildren();
    for (const [i, j] of f.links) {
      const [p, q] = [f.positions[i], f.positions[j]];
      node('line', Object.assign({ x1: p[0], y1: flip(p[1]), x2: q[0], y2: flip(q[1]), stroke: '#555', 'stroke-width': 1, 'stroke-opacity': 0.6 }, thin), links);
    }
    if (cursor) { cursor.setAttribute('x1', tx(f.t)); cursor.setAttribute('x2', tx(f.t)); }
  }

  let timer = null;
  const stop = () => { clearInterval(timer); timer = null; play.textContent = 'Play'; };
  play.addEventListener('click', () => {
    if (timer) { stop(); return; }
    if (+slider.value >= A.frames.length - 1) slider.value = 0;
    play.textContent = 'Pause';
    timer = setInterval(() => {
      const k = +slider.value + 1;
      if (k >= A.frames.length) { stop(); return; }
      slider.value = k;
      show(k);
    }, 50);
  });
  slider.addEventListener('input', () => { stop(); show(+slider.value); });
  show(0);
})();
