// Speed and collective thrust against time for one trajectory (the viewer's side plot), with
// the robot's limits as dashed lines when known. Pure: trajectory samples
// [[t, px, py, pz, vx, vy, vz, thrust], ...] -> {data, layout}.

export function speedSeries(trajectory) {
  const t = [];
  const speed = [];
  const thrust = [];
  for (const row of trajectory ?? []) {
    t.push(row[0]);
    speed.push(Math.hypot(row[4], row[5], row[6]));
    thrust.push(row[7] ?? null);
  }
  return { t, speed, thrust };
}

export function speedThrustFigure(trajectory, { colour = '#1f77b4', title = '', vMax, thrustMax } = {}) {
  const { t, speed, thrust } = speedSeries(trajectory);
  const data = [
    { type: 'scatter', mode: 'lines', name: 'speed (m/s)', x: t, y: speed, line: { color: colour } },
    {
      type: 'scatter', mode: 'lines', name: 'thrust (N)', x: t, y: thrust, yaxis: 'y2',
      line: { color: colour, dash: 'dot' },
    },
  ];
  const tEnd = t.length ? t[t.length - 1] : 1;
  const limit = (y, axis, name) => ({
    type: 'scatter', mode: 'lines', name, x: [0, tEnd], y: [y, y], yaxis: axis, hoverinfo: 'skip',
    line: { color: '#999', dash: 'dash', width: 1 }, showlegend: false,
  });
  if (Number.isFinite(vMax)) data.push(limit(vMax, 'y', 'v max'));
  if (Number.isFinite(thrustMax)) data.push(limit(thrustMax, 'y2', 'thrust max'));
  const layout = {
    title: { text: title, font: { size: 13 } },
    margin: { l: 50, r: 50, t: title ? 30 : 10, b: 40 },
    xaxis: { title: { text: 't (s)' } },
    yaxis: { title: { text: 'speed (m/s)' }, rangemode: 'tozero' },
    yaxis2: { title: { text: 'thrust (N)' }, overlaying: 'y', side: 'right', rangemode: 'tozero' },
    legend: { orientation: 'h', y: -0.3 },
    showlegend: true,
  };
  return { data, layout };
}
