// The live view's plots (Chart.js): joint angles, errors against the truth and health, over the
// last CHART_WINDOW_S up to the frame shown.
'use strict';
Chart.defaults.font.size = 11;
Chart.defaults.animation = false;
function lineChart(canvas, lines, yTitle, y1Title) {
  const scales = { x: { type: 'linear', title: { display: true, text: 'device time [s]' } },
                   y: { title: { display: true, text: yTitle } } };
  if (y1Title) scales.y1 = { position: 'right', grid: { drawOnChartArea: false }, beginAtZero: true,
                             title: { display: true, text: y1Title } };
  return new Chart(canvas.getContext('2d'), {
    type: 'line',
    data: { datasets: lines.map((l) => ({ label: l.name, data: [], borderColor: l.color,
      backgroundColor: l.color, borderWidth: 1.5, pointRadius: 0, borderDash: l.dash || [],
      stepped: !!l.stepped, yAxisID: l.y1 ? 'y1' : 'y', spanGaps: false })) },
    options: { responsive: true, maintainAspectRatio: false, parsing: false, normalized: true,
               animation: false, events: [], scales,
               plugins: { legend: { labels: { boxWidth: 12, boxHeight: 3 } } } },
  });
}
const jointChart = lineChart($('joint-chart'), [
  { name: 'elbow flexion', color: '#2563eb' }, { name: 'pronation', color: '#16a34a' },
  { name: 'carrying', color: '#dc2626' }, { name: 'flexion (paper)', color: '#9ca3af', dash: [5, 4] },
  { name: 'elbow flexion, truth', color: '#1e3a8a', dash: [2, 3] }], 'deg');
const errorChart = lineChart($('error-chart'), [
  { name: 'upper arm attitude', color: '#7c3aed' }, { name: 'forearm attitude', color: '#0891b2' },
  { name: 'elbow flexion', color: '#ea580c' }], 'deg');
const healthChart = lineChart($('health-chart'), [
  { name: 'frame rate', color: '#2563eb' },
  { name: 'lost + CRC + rejected + gaps', color: '#dc2626', y1: true, stepped: true },
  { name: 'upper-arm flags', color: '#b45309', y1: true, stepped: true },
  { name: 'forearm flags', color: '#0f766e', y1: true, stepped: true }], 'Hz', 'count');

// The points of columns `ys` over [t0, t1], at most CHART_POINTS per line (every k-th).
function series(tCol, ys, t0, t1) {
  let a = 0, b = tCol.length;
  while (a < b && tCol[a] < t0) ++a;
  while (b > a && tCol[b - 1] > t1) --b;
  const k = Math.max(1, Math.ceil((b - a) / CHART_POINTS));
  return ys.map((col) => {
    const out = [];
    for (let i = a; i < b; i += k) out.push({ x: tCol[i], y: col[i] === null ? NaN : col[i] });
    return out;
  });
}

function setData(chart, data, t0, t1) {
  data.forEach((d, k) => { chart.data.datasets[k].data = d; });
  chart.options.scales.x.min = t0;
  chart.options.scales.x.max = t1;
  chart.update('none');
  return data.reduce((s, d) => s + d.length, 0);
}

function drawCharts() {
  const n = H.t.length;
  if (!n) return;
  const i = state.paused ? Math.min(Math.max(shownI, 0), n - 1) : n - 1;
  // The last CHART_WINDOW_S up to the frame shown, or less at the start of a session.
  const t1 = Math.max(H.t[i], H.t[0] + 1), t0 = Math.max(t1 - CHART_WINDOW_S, H.t[0]);
  jointChart.data.datasets[4].hidden = !state.has_truth;  // the true flexion, when known
  state.charts.joint_points = setData(jointChart,
    series(H.t, [H.elbow, H.pron, H.carry, H.paper, H.elbowT], t0, t1), t0, t1);
  state.charts.error_points = setData(errorChart,
    series(H.t, [H.errU, H.errF, H.errElbow], t0, t1), t0, t1);
  state.charts.health_points = setData(healthChart,
    series(healthH.t, [healthH.rate, healthH.linkErrors, healthH.upperFlags, healthH.foreFlags], t0, t1), t0, t1);
  $('error-title').textContent = state.has_truth ? 'Errors against truth [deg]'
                                                 : 'Errors against truth [deg]: no truth from this source';
  ++state.charts.updates;
}
setInterval(() => { if (!state.paused) drawCharts(); }, CHART_MS);
