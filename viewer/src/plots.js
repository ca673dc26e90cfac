// The Fig. 8 curves of one pair over a run (distance, repulsive force, damping force), drawn on a
// plain 2D canvas as three stacked plots sharing the time axis, with a cursor at the current time.

const kSeries = [
  { key: 'd', label: 'distance d [m]', colour: '#1f5fbf' },
  { key: 'F_rep', label: 'repulsive force F_rep [N]', colour: '#c0392b' },
  { key: 'F_damp', label: 'damping force F_damp [N]', colour: '#2e8b57' },
];

function niceRange(values) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const v of values) {
    if (v < lo) lo = v;
    if (v > hi) hi = v;
  }
  if (!Number.isFinite(lo)) return [0, 1];
  if (hi - lo < 1e-9) {
    const pad = Math.max(Math.abs(hi) * 0.1, 1e-3);
    return [lo - pad, hi + pad];
  }
  const pad = (hi - lo) * 0.08;
  return [lo - pad, hi + pad];
}

function formatTick(v) {
  const a = Math.abs(v);
  if (a !== 0 && (a < 1e-2 || a >= 1e4)) return v.toExponential(1);
  return Number(v.toPrecision(3)).toString();
}

/**
 * Draw `pair` (with arrays d, F_rep, F_damp over `time`) on `canvas`; `cursorTime` marks now.
 * `extras` may hold horizontal reference lines per series, e.g. {d: [{value, label}]}.
 */
export function drawPairCurves(canvas, time, pair, cursorTime, extras = {}) {
  const dpr = window.devicePixelRatio || 1;
  const width = canvas.clientWidth;
  const height = canvas.clientHeight;
  if (canvas.width !== Math.round(width * dpr) || canvas.height !== Math.round(height * dpr)) {
    canvas.width = Math.round(width * dpr);
    canvas.height = Math.round(height * dpr);
  }
  const g = canvas.getContext('2d');
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  g.clearRect(0, 0, width, height);
  g.font = '11px sans-serif';
  if (!pair || time.length === 0) {
    g.fillStyle = '#666';
    g.fillText('no pair of this run entered d_start', 10, 20);
    return;
  }
  const left = 52;
  const right = 8;
  const top = 6;
  const bottom = 18;
  const gap = 8;
  const plotHeight = (height - top - bottom - gap * (kSeries.length - 1)) / kSeries.length;
  const t0 = time[0];
  const t1 = time[time.length - 1] > t0 ? time[time.length - 1] : t0 + 1;
  const xOf = (t) => left + ((t - t0) / (t1 - t0)) * (width - left - right);

  kSeries.forEach((series, k) => {
    const y0 = top + k * (plotHeight + gap);
    const values = pair[series.key];
    const [lo, hi] = niceRange(values.concat((extras[series.key] || []).map((e) => e.value)));
    const yOf = (v) => y0 + plotHeight - ((v - lo) / (hi - lo)) * plotHeight;
    g.strokeStyle = '#bbb';
    g.lineWidth = 1;
    g.strokeRect(left, y0, width - left - right, plotHeight);
    g.fillStyle = '#444';
    g.textAlign = 'right';
    g.fillText(formatTick(hi), left - 4, y0 + 9);
    g.fillText(formatTick(lo), left - 4, y0 + plotHeight);
    g.textAlign = 'left';
    g.fillText(series.label, left + 4, y0 + 11);
    for (const e of extras[series.key] || []) {
      g.strokeStyle = '#999';
      g.setLineDash([4, 3]);
      g.beginPath();
      g.moveTo(left, yOf(e.value));
      g.lineTo(width - right, yOf(e.value));
      g.stroke();
      g.setLineDash([]);
      g.fillStyle = '#777';
      g.textAlign = 'right';
      g.fillText(e.label, width - right - 2, yOf(e.value) - 2);
      g.textAlign = 'left';
    }
    g.strokeStyle = series.colour;
    g.lineWidth = 1.5;
    g.beginPath();
    for (let i = 0; i < time.length; ++i) {
      const x = xOf(time[i]);
      const y = yOf(values[i]);
      if (i === 0) g.moveTo(x, y);
      else g.lineTo(x, y);
    }
    g.stroke();
  });
  g.fillStyle = '#444';
  g.textAlign = 'left';
  g.fillText(`${formatTick(t0)} s`, left, height - 4);
  g.textAlign = 'right';
  g.fillText(`${formatTick(t1)} s`, width - right, height - 4);
  g.textAlign = 'left';
  const xc = xOf(cursorTime);
  g.strokeStyle = '#111';
  g.lineWidth = 1;
  g.beginPath();
  g.moveTo(xc, top);
  g.lineTo(xc, height - bottom);
  g.stroke();
}
