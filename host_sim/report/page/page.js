// report.html's script: draws every figure from the embedded data (#report-data), with inline
// SVG for the series and <canvas> for the maps, and no library. When it is done it marks
// #report-status ready and writes what it plotted into #plotted-numbers, so that the figures
// can be checked against metrics.csv and agents.csv.
(function () {
  'use strict';

  var SVG_NS = 'http://www.w3.org/2000/svg';  // a namespace name, never fetched
  var TAB10 = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2', '#7f7f7f',
               '#bcbd22', '#17becf'];
  // Viridis at t = 0, 0.1, …, 1: the same colour map as the PNG pictures.
  var VIRIDIS = [[68, 1, 84], [72, 36, 117], [65, 68, 135], [53, 95, 141], [42, 120, 142], [33, 145, 140],
                 [34, 168, 132], [68, 191, 112], [122, 209, 81], [189, 223, 38], [253, 231, 37]];
  var MODE_COLOURS = { coverage: '#2ca02c', waypoint: '#1f77b4', idle: '#9aa3b5', stopped: '#ff7f0e',
                       dead: '#d62728' };
  var MAP_WIDTH_PX = 360;

  var data = JSON.parse(document.getElementById('report-data').textContent);
  var root = document.getElementById('report');
  var plotted = {};    // attribute name -> value, written into #plotted-numbers at the end
  var failures = [];

  // ---- small helpers -------------------------------------------------------------------------
  function el(tag, attrs, children) {
    var node = document.createElement(tag);
    setAttrs(node, attrs);
    append(node, children);
    return node;
  }
  function svg(tag, attrs, children) {
    var node = document.createElementNS(SVG_NS, tag);
    setAttrs(node, attrs);
    append(node, children);
    return node;
  }
  function setAttrs(node, attrs) {
    if (!attrs) return;
    Object.keys(attrs).forEach(function (k) {
      if (attrs[k] !== null && attrs[k] !== undefined) node.setAttribute(k, String(attrs[k]));
    });
  }
  function append(node, children) {
    if (children === null || children === undefined) return;
    if (!Array.isArray(children)) children = [children];
    children.forEach(function (c) {
      if (c === null || c === undefined) return;
      node.appendChild(typeof c === 'string' || typeof c === 'number' ? document.createTextNode(String(c)) : c);
    });
  }
  function finite(v) { return typeof v === 'number' && isFinite(v); }
  function fmt(v) {
    if (v === null || v === undefined) return '–';
    if (typeof v === 'boolean') return v ? 'yes' : 'no';
    if (typeof v !== 'number') return String(v);
    if (!isFinite(v)) return '–';
    var a = Math.abs(v);
    if (a !== 0 && (a < 1e-3 || a >= 1e6)) return v.toExponential(3);
    return String(Number(v.toPrecision(5)));
  }
  function colourOf(i) { return TAB10[i % TAB10.length]; }
  function viridis(t) {
    if (!(t > 0)) t = 0;
    if (t > 1) t = 1;
    var pos = t * (VIRIDIS.length - 1);
    var lo = Math.floor(pos);
    var hi = Math.min(lo + 1, VIRIDIS.length - 1);
    var f = pos - lo;
    return [0, 1, 2].map(function (c) { return Math.round(VIRIDIS[lo][c] + (VIRIDIS[hi][c] - VIRIDIS[lo][c]) * f); });
  }
  function section(id, title) {
    var s = el('section', { id: id }, el('h2', null, title));
    root.appendChild(s);
    return s;
  }
  // Draws one figure; a figure that throws is reported and the others are still drawn.
  function figure(name, draw) {
    try {
      draw();
    } catch (e) {
      failures.push(name);
      window.dfcovNoteError('figure "' + name + '": ' + (e && e.stack ? e.stack : e));
    }
  }
  function agentIds() { return data.agents.map(function (a) { return a.id; }); }

  // ---- line charts (SVG) ---------------------------------------------------------------------
  function niceTicks(lo, hi, count) {
    if (!(hi > lo)) hi = lo + 1;
    var raw = (hi - lo) / count;
    var step = Math.pow(10, Math.floor(Math.log10(raw)));
    var ratio = raw / step;
    if (ratio >= 7.5) step *= 10; else if (ratio >= 3.5) step *= 5; else if (ratio >= 1.5) step *= 2;
    var ticks = [];
    for (var v = Math.ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) ticks.push(Number(v.toPrecision(12)));
    return ticks;
  }

  // series: [{name, x, y, colour, dash, width}]; refs: [{y, label}]. Returns the SVG and, per
  // series, the points it drew (a null y breaks the line and is not a point).
  function lineChart(opt) {
    var W = 1100, H = 250, L = 84, R = opt.series.length > 1 || (opt.refs || []).length ? 190 : 30, T = 28, B = 46;
    var xs = [], ys = [];
    opt.series.forEach(function (s) {
      for (var k = 0; k < s.x.length; ++k) {
        if (finite(s.x[k]) && finite(s.y[k])) { xs.push(s.x[k]); ys.push(s.y[k]); }
      }
    });
    (opt.refs || []).forEach(function (r) { if (finite(r.y)) ys.push(r.y); });
    var x0 = xs.length ? Math.min.apply(null, xs) : 0, x1 = xs.length ? Math.max.apply(null, xs) : 1;
    var y0 = ys.length ? Math.min.apply(null, ys) : 0, y1 = ys.length ? Math.max.apply(null, ys) : 1;
    if (opt.yFromZero) y0 = Math.min(0, y0);
    if (!(x1 > x0)) x1 = x0 + 1;
    if (!(y1 > y0)) { y1 = y0 + (Math.abs(y0) > 0 ? Math.abs(y0) * 0.1 : 1); }
    y1 += (y1 - y0) * 0.04;
    var px = function (x) { return L + (x - x0) / (x1 - x0) * (W - L - R); };
    var py = function (y) { return H - B - (y - y0) / (y1 - y0) * (H - T - B); };
    var chart = svg('svg', { viewBox: '0 0 ' + W + ' ' + H, 'class': 'chart', role: 'img', 'aria-label': opt.title });
    chart.appendChild(svg('text', { x: L, y: 18, 'font-weight': 600 }, opt.title));
    niceTicks(y0, y1, 5).forEach(function (t) {
      if (t < y0 || t > y1) return;
      chart.appendChild(svg('line', { x1: L, x2: W - R, y1: py(t), y2: py(t), 'class': 'grid' }));
      chart.appendChild(svg('text', { x: L - 6, y: py(t) + 4, 'text-anchor': 'end' }, fmt(t)));
    });
    niceTicks(x0, x1, 8).forEach(function (t) {
      if (t < x0 || t > x1) return;
      chart.appendChild(svg('line', { x1: px(t), x2: px(t), y1: H - B, y2: H - B + 5, 'class': 'axis' }));
      chart.appendChild(svg('text', { x: px(t), y: H - B + 18, 'text-anchor': 'middle' }, fmt(t)));
    });
    chart.appendChild(svg('line', { x1: L, x2: W - R, y1: H - B, y2: H - B, 'class': 'axis' }));
    chart.appendChild(svg('line', { x1: L, x2: L, y1: T, y2: H - B, 'class': 'axis' }));
    chart.appendChild(svg('text', { x: (L + W - R) / 2, y: H - 6, 'text-anchor': 'middle' }, opt.xLabel));
    chart.appendChild(svg('text', { x: 12, y: (T + H - B) / 2, 'text-anchor': 'middle',
                                    transform: 'rotate(-90 12 ' + (T + H - B) / 2 + ')' }, opt.yLabel));
    var legend = [];
    (opt.refs || []).forEach(function (r) {
      if (!finite(r.y)) return;
      chart.appendChild(svg('line', { x1: L, x2: W - R, y1: py(r.y), y2: py(r.y), 'class': 'ref' }));
      legend.push({ name: r.label, colour: '#c0392b', dash: '5 4' });
    });
    var drawn = opt.series.map(function (s) {
      var d = '', pen = false, points = 0, first = null, last = null;
      for (var k = 0; k < s.x.length; ++k) {
        if (!finite(s.x[k]) || !finite(s.y[k])) { pen = false; continue; }
        d += (pen ? 'L' : 'M') + px(s.x[k]).toFixed(1) + ' ' + py(s.y[k]).toFixed(1);
        pen = true;
        ++points;
        if (first === null) first = s.y[k];
        last = s.y[k];
      }
      if (d) {
        chart.appendChild(svg('path', { d: d, fill: 'none', stroke: s.colour, 'stroke-width': s.width || 1.6,
                                        'stroke-dasharray': s.dash || null }));
      }
      legend.push({ name: s.name, colour: s.colour, dash: s.dash });
      return { name: s.name, points: points, first: first, last: last };
    });
    if (legend.length > 1) {
      var shown = legend.slice(0, 14);
      shown.forEach(function (item, k) {
        var y = T + 10 + k * 17;
        chart.appendChild(svg('line', { x1: W - R + 14, x2: W - R + 38, y1: y, y2: y, stroke: item.colour,
                                        'stroke-width': 2, 'stroke-dasharray': item.dash || null }));
        chart.appendChild(svg('text', { x: W - R + 44, y: y + 4 }, item.name));
      });
      if (legend.length > shown.length) {
        chart.appendChild(svg('text', { x: W - R + 14, y: T + 10 + shown.length * 17 + 4 },
                              '+ ' + (legend.length - shown.length) + ' more'));
      }
    }
    return { node: chart, drawn: drawn };
  }

  // ---- maps (canvas) -------------------------------------------------------------------------
  var world = data.scenario.world;
  var mapRows = data.maps.rows, mapCols = data.maps.cols;
  function decodeGrid(grid) {
    var bytes = atob(grid.bytes);
    var n = mapRows * mapCols;
    if (bytes.length !== n) throw new Error('grid of ' + bytes.length + ' cells for a ' + mapRows + ' x ' + mapCols + ' map');
    var values = new Float64Array(n);
    for (var k = 0; k < n; ++k) {
      var q = bytes.charCodeAt(k);
      values[k] = q === 255 ? NaN : grid.min + q / 254 * (grid.max - grid.min);
    }
    return values;
  }
  function mapSize(widthPx) {
    var w = world.cols * world.cell_m, h = world.rows * world.cell_m;
    return { w: widthPx, h: Math.max(40, Math.round(widthPx * h / w)) };
  }
  function toCanvas(size) {
    var w = world.cols * world.cell_m, h = world.rows * world.cell_m;
    return function (x, y) {
      return [(x - world.origin_x_m) / w * size.w, size.h - (y - world.origin_y_m) / h * size.h];
    };
  }
  // Paints `values` (row 0 = lowest y, at the bottom) scaled to [0, vmax] onto a new canvas.
  function paintGrid(values, vmax, widthPx) {
    var size = mapSize(widthPx);
    var cells = document.createElement('canvas');
    cells.width = mapCols;
    cells.height = mapRows;
    var cctx = cells.getContext('2d');
    var image = cctx.createImageData(mapCols, mapRows);
    for (var r = 0; r < mapRows; ++r) {
      for (var c = 0; c < mapCols; ++c) {
        var v = values[r * mapCols + c];
        var rgb = isNaN(v) ? [160, 160, 160] : viridis(vmax > 0 ? v / vmax : 0);
        var at = ((mapRows - 1 - r) * mapCols + c) * 4;
        image.data[at] = rgb[0]; image.data[at + 1] = rgb[1]; image.data[at + 2] = rgb[2]; image.data[at + 3] = 255;
      }
    }
    cctx.putImageData(image, 0, 0);
    var canvas = document.createElement('canvas');
    canvas.width = size.w;
    canvas.height = size.h;
    var ctx = canvas.getContext('2d');
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(cells, 0, 0, size.w, size.h);
    return { canvas: canvas, ctx: ctx, at: toCanvas(size), size: size };
  }
  function drawObstacles(map, obstacles) {
    (obstacles || []).forEach(function (o) {
      if (!o.outline.length) return;
      var ctx = map.ctx;
      ctx.beginPath();
      o.outline.forEach(function (p, k) { var q = map.at(p[0], p[1]); if (k) ctx.lineTo(q[0], q[1]); else ctx.moveTo(q[0], q[1]); });
      ctx.closePath();
      ctx.fillStyle = o.moving ? 'rgba(235,235,235,0.55)' : 'rgba(110,110,110,0.85)';
      ctx.fill();
      ctx.setLineDash(o.moving ? [4, 3] : []);
      ctx.strokeStyle = '#ffffff';
      ctx.lineWidth = 1;
      ctx.stroke();
      ctx.setLineDash([]);
    });
  }
  function drawMarker(map, pose, label, colour) {
    var ctx = map.ctx, q = map.at(pose[0], pose[1]);
    ctx.beginPath();
    ctx.arc(q[0], q[1], 5, 0, 2 * Math.PI);
    ctx.fillStyle = colour;
    ctx.fill();
    ctx.strokeStyle = '#ffffff';
    ctx.lineWidth = 1.5;
    ctx.stroke();
    if (finite(pose[2])) {
      ctx.beginPath();
      ctx.moveTo(q[0], q[1]);
      ctx.lineTo(q[0] + 11 * Math.cos(pose[2]), q[1] - 11 * Math.sin(pose[2]));
      ctx.stroke();
    }
    ctx.font = '12px sans-serif';
    ctx.fillStyle = '#ffffff';
    ctx.fillText(label, q[0] + 7, q[1] - 7);
  }
  function colourBar(vmax, label) {
    var bar = document.createElement('canvas');
    bar.width = 180;
    bar.height = 10;
    var ctx = bar.getContext('2d');
    for (var k = 0; k < bar.width; ++k) {
      var rgb = viridis(k / (bar.width - 1));
      ctx.fillStyle = 'rgb(' + rgb.join(',') + ')';
      ctx.fillRect(k, 0, 1, bar.height);
    }
    return el('div', { 'class': 'colour-bar' }, [label + ' 0', bar, fmt(vmax)]);
  }
  function maxOf(grids) {
    var m = 0;
    grids.forEach(function (g) { if (g && finite(g.max)) m = Math.max(m, g.max); });
    return m > 0 ? m : 1;
  }

  // ---- the page ------------------------------------------------------------------------------
  var summary = data.summary || {};
  document.title = data.scenario.name + ' — dfsim run report';

  figure('heading', function () {
    var s = el('header', { id: 'heading' });
    s.appendChild(el('h1', null, data.scenario.name));
    if (data.scenario.description) s.appendChild(el('p', { 'class': 'description' }, data.scenario.description));
    var overrides = (summary.overrides || []).length ? ' · overrides: ' + summary.overrides.join(', ') : '';
    s.appendChild(el('p', { 'class': 'meta' },
      'mode ' + data.scenario.mode + (summary.processes ? ' (' + summary.processes.actuation + ' actuation)' : '') +
      ' · ' + data.agents.length + ' agents · ' + fmt(data.scenario.duration_s) + ' s simulated in ' +
      fmt(summary.wall_time_s) + ' s wall · dfsim ' + (summary.version || '?') + ' (commit ' + (summary.commit || '?') + ')' +
      ' · ' + (data.scenario.file || '') + overrides));
    root.appendChild(s);
  });

  figure('summary', function () {
    var s = section('summary', 'Summary');
    var fin = summary.final || {}, run = summary.run || {};
    var cards = [
      ['ξ/ξ0 at the end', fin.xi_norm],
      ['covered fraction at the end', fin.covered_fraction],
      ['closest pair over the run [m]', run.min_pair_distance],
      ['collisions (most at once)', run.max_collisions, run.max_collisions > 0],
      ['steps', summary.steps],
      ['real-time factor', summary.real_time_factor],
      ['mean ξ/ξ0, second half', run.xi_norm_mean_second_half]
    ];
    if (summary.obstacles) cards.push(['closest to an obstacle [m]', summary.obstacles.min_distance, summary.obstacles.collision_agent_steps > 0]);
    if (summary.connectivity) cards.push(['smallest true λ2', summary.connectivity.min_lambda2_true, summary.connectivity.disconnected]);
    if (summary.energy && summary.energy.final) cards.push(['energy, team total', summary.energy.final.total]);
    var errors = 0;
    Object.keys(summary.controller_errors || {}).forEach(function (k) { errors += summary.controller_errors[k]; });
    cards.push(['controller errors', errors, errors > 0]);
    var box = el('div', { 'class': 'cards' });
    cards.forEach(function (c) {
      box.appendChild(el('div', { 'class': 'card' + (c[2] ? ' bad' : '') },
                         [el('div', { 'class': 'value' }, fmt(c[1])), el('div', { 'class': 'label' }, c[0])]));
    });
    s.appendChild(box);
    // Every figure of summary.json, flattened (the robots' health has its own section).
    var rows = [];
    (function flatten(prefix, v) {
      if (v !== null && typeof v === 'object' && !Array.isArray(v)) {
        Object.keys(v).forEach(function (k) {
          if (prefix === 'processes' && k === 'agents') return;
          flatten(prefix ? prefix + '.' + k : k, v[k]);
        });
      } else {
        rows.push([prefix, Array.isArray(v) ? v.join(', ') : v]);
      }
    })('', summary);
    var table = el('table', { id: 'summary-table' }, el('tr', null, [el('th', null, 'summary.json'), el('th', null, 'value')]));
    rows.forEach(function (r) {
      table.appendChild(el('tr', null, [el('td', null, r[0]), el('td', { 'class': typeof r[1] === 'number' ? 'number' : null }, fmt(r[1]))]));
    });
    s.appendChild(el('details', null, [el('summary', null, 'all of summary.json (' + rows.length + ' figures)'), table]));
  });

  figure('health', function () {
    var p = summary.processes;
    if (!p) { plotted['health-agents'] = 'none'; return; }
    var s = section('health', 'Robots\' health (process mode)');
    s.setAttribute('data-agents', Object.keys(p.agents || {}).length);
    s.appendChild(el('p', { 'class': 'note' }, 'Actuation ' + p.actuation + ', DDS domain ' + p.domain_id +
      ', largest dfagent peak RSS ' + fmt(p.agent_peak_rss_kb_max) + ' kB. From summary.json\'s "processes".'));
    var heads = ['agent', 'state', 'steps done', 'peak RSS [kB]', 'loop overruns', 'rejected samples', 'faults',
                 'watchdog trips', 'controller errors', 'scans sent / used',
                 'λ̂2', 'consensus rounds missed', 'torque mode', 'peak wheel torque [N m]', 'drives'];
    var table = el('table', { id: 'health-table' }, el('tr', null, heads.map(function (h) { return el('th', null, h); })));
    Object.keys(p.agents || {}).forEach(function (id) {
      var a = p.agents[id];
      var state = a.killed ? 'killed at ' + fmt(a.dead_at_s) + ' s' : a.dead ? 'died at ' + fmt(a.dead_at_s) + ' s' : 'alive';
      var drives = (a.drives || []).map(function (d) {
        var errs = (d.errors || []).length ? d.errors.join(' ') : 'no error';
        return 'node ' + d.node + ': state ' + d.axis_state + ', mode ' + d.control_mode + ', ' + errs;
      });
      var bad = a.dead || (a.drives || []).some(function (d) { return d.axis_error !== 0; });
      var scans = a.scans ? fmt(a.scans.sent) + ' / ' + fmt(a.scans.used) : '–';
      var conn = a.connectivity || {};
      var errors = summary.controller_errors ? summary.controller_errors[id] : null;
      var faults = typeof a.faults === 'number' ? '0x' + a.faults.toString(16) : null;
      var cells = [id, state, a.steps_done, a.peak_rss_kb, a.loop_overruns, a.rejected_samples, faults,
                   a.watchdog_trips, errors, scans, conn.lambda2_estimate,
                   conn.rounds_missed, a.torque_mode, a.peak_wheel_torque_nm,
                   drives.length ? drives.join('; ') : 'none (' + p.actuation + ' actuation)'];
      table.appendChild(el('tr', { 'class': bad ? 'bad' : null }, cells.map(function (c) {
        return el('td', { 'class': typeof c === 'number' ? 'number' : null }, fmt(c));
      })));
    });
    s.appendChild(table);
    plotted['health-agents'] = Object.keys(p.agents || {}).length;
  });

  var over = section('over-time', 'Over time');
  var m = data.metrics;
  over.appendChild(el('p', { 'class': 'note' }, m.rows + ' logged steps in metrics.csv' +
    (m.t.length < m.rows ? ', ' + m.t.length + ' of them plotted (the distances are the least over each stretch)' : '') + '.'));

  figure('xi', function () {
    var c = lineChart({ title: 'Normalised cost ξ/ξ0', xLabel: 't [s]', yLabel: 'ξ/ξ0', yFromZero: true,
                        series: [{ name: 'ξ/ξ0', x: m.t, y: m.xi_norm, colour: colourOf(0), width: 2 }] });
    over.appendChild(c.node);
    plotted['xi-points'] = c.drawn[0].points;
    plotted['xi-first'] = c.drawn[0].first;
    plotted['xi-last'] = c.drawn[0].last;
  });

  figure('coverage', function () {
    var series = [{ name: 'covered fraction', x: m.t, y: m.covered_fraction, colour: colourOf(2), width: 2 }];
    if (summary.obstacles) series.push({ name: 'of the reachable cells', x: m.t, y: m.covered_fraction_reachable, colour: colourOf(1), dash: '6 3' });
    var c = lineChart({ title: 'Coverage: share of the weighted cells where the task is met', xLabel: 't [s]',
                        yLabel: 'covered fraction', yFromZero: true, series: series });
    over.appendChild(c.node);
    plotted['covered-points'] = c.drawn[0].points;
    plotted['covered-last'] = c.drawn[0].last;
  });

  figure('trajectories', function () {
    var s = section('trajectories', 'Trajectories');
    var background = data.maps.desired.length ? data.maps.desired[0] : null;
    var values = background ? decodeGrid(background) : new Float64Array(mapRows * mapCols);
    var map = paintGrid(values, background ? maxOf([background]) : 1, 640);
    drawObstacles(map, data.trajectory_obstacles);
    var counts = [], ends = [];
    data.agents.forEach(function (a, i) {
      var ctx = map.ctx, pen = false, points = 0;
      ctx.beginPath();
      for (var k = 0; k < a.x.length; ++k) {
        if (!finite(a.x[k]) || !finite(a.y[k])) { pen = false; continue; }
        var q = map.at(a.x[k], a.y[k]);
        if (pen) ctx.lineTo(q[0], q[1]); else ctx.moveTo(q[0], q[1]);
        pen = true;
        ++points;
      }
      ctx.strokeStyle = '#ffffff';
      ctx.lineWidth = 4;
      ctx.stroke();
      ctx.strokeStyle = colourOf(i);
      ctx.lineWidth = 2;
      ctx.stroke();
      var n = a.x.length;
      if (n) {
        var start = map.at(a.x[0], a.y[0]);
        ctx.beginPath();
        ctx.arc(start[0], start[1], 4, 0, 2 * Math.PI);
        ctx.strokeStyle = colourOf(i);
        ctx.stroke();
        drawMarker(map, [a.x[n - 1], a.y[n - 1], a.theta[n - 1]], String(a.id), colourOf(i));
        ends.push(a.x[n - 1] + ' ' + a.y[n - 1]);
      }
      counts.push(points);
    });
    s.appendChild(el('div', { 'class': 'map' }, [
      el('div', { 'class': 'caption' }, 'Every agent\'s path (agents.csv) over the task map d* at t = ' +
         (data.maps.times.length ? fmt(data.maps.times[0]) + ' s' : '– (no map logged)') + '; hollow circle: start, filled: end.'),
      map.canvas, colourBar(background ? maxOf([background]) : 1, 'd*')]));
    plotted['agents'] = data.agents.length;
    plotted['agent-ids'] = agentIds().join(',');
    plotted['trajectory-points'] = counts.join(',');
    plotted['trajectory-ends'] = ends.join(',');
  });

  figure('maps', function () {
    var s = section('maps', 'Maps at the logged times');
    var maps = data.maps, times = maps.times;
    plotted['map-times'] = times.length;
    if (!times.length) {
      s.appendChild(el('p', { 'class': 'note' }, 'The scenario logs no maps ([output] task_map_times_s = []).'));
      plotted['map-rows'] = 0;
      plotted['map-cols'] = 0;
      plotted['estimate-agents'] = 0;
      return;
    }
    var estimateIds = Object.keys(maps.estimates);
    var scale = { desired: maxOf(maps.desired), coverage: maxOf(maps.coverage), estimate: 1 };
    var all = [];
    estimateIds.forEach(function (id) { all = all.concat(maps.estimates[id]); });
    // Î grows without bound past C* (effective coverage keeps crediting); above C* the task is
    // met, so the colours stop there and the early, small estimates still show.
    var required = data.scenario.required_coverage;
    scale.estimate = finite(required) && required > 0 ? required : maxOf(all);
    var slider = el('input', { type: 'range', id: 'map-time', min: 0, max: times.length - 1, step: 1, value: 0 });
    var label = el('span', { id: 'map-time-label' });
    var play = el('button', { type: 'button', id: 'map-play' }, 'play');
    var select = el('select', { id: 'estimate-agent' });
    estimateIds.forEach(function (id) { select.appendChild(el('option', { value: id }, 'agent ' + id)); });
    var controls = el('div', { 'class': 'controls' }, [el('label', { 'for': 'map-time' }, 'time'), slider, label, play]);
    if (estimateIds.length) controls.appendChild(el('label', null, ['estimate of ', select]));
    s.appendChild(controls);
    var panels = el('div', { 'class': 'maps' });
    s.appendChild(panels);
    var files = el('p', { 'class': 'note' });
    s.appendChild(files);
    var drawnRows = 0, drawnCols = 0;

    function panel(grid, vmax, caption, barLabel, k) {
      var values = decodeGrid(grid);
      drawnRows = mapRows;
      drawnCols = values.length / mapRows;
      var map = paintGrid(values, vmax, MAP_WIDTH_PX);
      drawObstacles(map, maps.obstacles[k]);
      (maps.poses[k] || []).forEach(function (p, i) { drawMarker(map, p, String(data.agents[i] ? data.agents[i].id : i), colourOf(i)); });
      return el('div', { 'class': 'map' }, [el('div', { 'class': 'caption' }, caption), map.canvas, colourBar(vmax, barLabel)]);
    }
    function show(k) {
      var t = fmt(times[k]) + ' s';
      label.textContent = 't = ' + t + ' (' + (k + 1) + ' of ' + times.length + ')';
      while (panels.firstChild) panels.removeChild(panels.firstChild);
      panels.appendChild(panel(maps.desired[k], scale.desired, 'Task map d* at t = ' + t, 'd*', k));
      panels.appendChild(panel(maps.coverage[k], scale.coverage, 'Team coverage d (true cTDF) at t = ' + t, 'd', k));
      var id = select.value;
      var names = 'task_map_' + maps.tags[k] + '.npy, ctdf_' + maps.tags[k] + '.npy';
      if (estimateIds.length && maps.estimates[id][k]) {
        panels.appendChild(panel(maps.estimates[id][k], scale.estimate,
                                 'Agent ' + id + '\'s estimate Î of the coverage delivered, at t = ' + t +
                                 (finite(required) ? ' (the colours stop at C* = ' + fmt(required) + ')' : ''), 'Î', k));
        names += ', estimate_' + id + '_' + maps.tags[k] + '.npy';
      } else {
        panels.appendChild(el('div', { 'class': 'map' }, el('p', { 'class': 'note' },
          data.scenario.mode === 'in-process' ? 'No agent estimates: this task keeps none.'
                                              : 'No agent estimates: in process mode they stay inside the dfagents.')));
      }
      files.textContent = 'The exact numbers: ' + names + ' (numpy.load; shape (' + mapRows + ', ' + mapCols + '), row 0 the lowest y). ' +
                          'The colours of a kind share one scale over all times.';
    }
    var timer = null;
    slider.addEventListener('input', function () { show(Number(slider.value)); });
    select.addEventListener('change', function () { show(Number(slider.value)); });
    play.addEventListener('click', function () {
      if (timer) { clearInterval(timer); timer = null; play.textContent = 'play'; return; }
      play.textContent = 'pause';
      timer = setInterval(function () {
        slider.value = String((Number(slider.value) + 1) % times.length);
        show(Number(slider.value));
      }, 900);
    });
    show(0);
    plotted['map-rows'] = drawnRows;
    plotted['map-cols'] = drawnCols;
    plotted['estimate-agents'] = estimateIds.length;
  });

  var distances = section('distances', 'Distances');

  figure('pair distances', function () {
    var series = [];
    var agents = data.agents;
    for (var i = 0; i < agents.length; ++i) {
      for (var j = i + 1; j < agents.length; ++j) {
        var a = agents[i], b = agents[j], y = [];
        var n = Math.min(a.x.length, b.x.length);
        for (var k = 0; k < n; ++k) {
          y.push(finite(a.x[k]) && finite(b.x[k]) ? Math.hypot(a.x[k] - b.x[k], a.y[k] - b.y[k]) : null);
        }
        series.push({ name: a.id + '–' + b.id, x: a.t.slice(0, n), y: y, colour: colourOf(series.length), width: 1.2 });
      }
    }
    if (!series.length) {
      distances.appendChild(el('p', { 'class': 'note' }, 'One agent: no pair distances.'));
      plotted['pair-series'] = 0;
      return;
    }
    series.push({ name: 'closest pair', x: m.t, y: m.min_pair_distance, colour: '#1d2330', width: 2.2, dash: '2 2' });
    var c = lineChart({ title: 'Distances between agents', xLabel: 't [s]', yLabel: 'distance [m]', yFromZero: true, series: series,
                        refs: [{ y: data.scenario.safety_m, label: 'r (safety)' }, { y: data.scenario.detection_m, label: 'R (detection)' }] });
    distances.appendChild(c.node);
    plotted['pair-series'] = series.length - 1;
  });

  figure('obstacle distances', function () {
    var any = m.min_obstacle_distance.some(finite);
    if (!any) { plotted['obstacle-points'] = 0; return; }
    var c = lineChart({ title: 'Closest agent to an obstacle surface', xLabel: 't [s]', yLabel: 'distance [m]', yFromZero: true,
                        series: [{ name: 'closest agent', x: m.t, y: m.min_obstacle_distance, colour: colourOf(3), width: 2 }],
                        refs: [{ y: data.scenario.obstacle_safety_m, label: 'r_o (safety)' }] });
    distances.appendChild(c.node);
    plotted['obstacle-points'] = c.drawn[0].points;
  });

  figure('connectivity', function () {
    if (!data.connectivity) return;
    var c = lineChart({ title: 'Algebraic connectivity λ2 of the true communication graph', xLabel: 't [s]', yLabel: 'λ2',
                        yFromZero: true, series: [{ name: 'true λ2', x: data.connectivity.t, y: data.connectivity.lambda2_true,
                                                    colour: colourOf(4), width: 2 }] });
    distances.appendChild(c.node);
  });

  // Created only when the run has something to show in it.
  var effort = null;
  function effortSection() {
    if (!effort) effort = section('energy', 'Energy and estimate errors');
    return effort;
  }

  figure('energy', function () {
    if (!data.energy_known) return;
    var c = lineChart({ title: 'Energy E_i = ∫ uᵀRu dt', xLabel: 't [s]', yLabel: 'E_i', yFromZero: true,
                        series: data.agents.map(function (a, i) { return { name: 'agent ' + a.id, x: a.t, y: a.energy, colour: colourOf(i) }; }) });
    effortSection().appendChild(c.node);
  });

  figure('estimate errors', function () {
    if (!data.agents.length || !data.agents[0].estimate_error) return;
    var c = lineChart({ title: "Each agent's error in its own task map, max |min(Î,C*) − min(I,C*)|/C*", xLabel: 't [s]',
                        yLabel: 'error', yFromZero: true,
                        series: data.agents.map(function (a, i) { return { name: 'agent ' + a.id, x: a.t, y: a.estimate_error, colour: colourOf(i) }; }) });
    effortSection().appendChild(c.node);
  });

  figure('modes', function () {
    var s = section('modes', 'Modes over time');
    var W = 1100, L = 80, R = 170, T = 10, rowH = 22, B = 34;
    var H = T + rowH * data.agents.length + B;
    var tEnd = data.scenario.duration_s > 0 ? data.scenario.duration_s : 1;
    var px = function (t) { return L + t / tEnd * (W - L - R); };
    var chart = svg('svg', { viewBox: '0 0 ' + W + ' ' + H, 'class': 'chart', role: 'img', 'aria-label': 'modes over time' });
    var used = {};
    data.agents.forEach(function (a, i) {
      var y = T + i * rowH;
      chart.appendChild(svg('text', { x: L - 8, y: y + rowH / 2 + 4, 'text-anchor': 'end' }, 'agent ' + a.id));
      a.modes.forEach(function (run, k) {
        var from = run[0], to = k + 1 < a.modes.length ? a.modes[k + 1][0] : (finite(a.last_t) ? a.last_t : tEnd);
        var name = data.mode_names[run[1]];
        used[name] = true;
        chart.appendChild(svg('rect', { x: px(from), y: y + 2, width: Math.max(1, px(to) - px(from)), height: rowH - 4,
                                        fill: MODE_COLOURS[name] || colourOf(run[1] + 4) }, svg('title', null, name + ' from ' + fmt(from) + ' s')));
      });
    });
    niceTicks(0, tEnd, 8).forEach(function (t) {
      if (t > tEnd) return;
      chart.appendChild(svg('text', { x: px(t), y: H - B + 16, 'text-anchor': 'middle' }, fmt(t)));
    });
    chart.appendChild(svg('text', { x: (L + W - R) / 2, y: H - 4, 'text-anchor': 'middle' }, 't [s]'));
    Object.keys(used).forEach(function (name, k) {
      chart.appendChild(svg('rect', { x: W - R + 14, y: T + k * 18, width: 14, height: 12, fill: MODE_COLOURS[name] || colourOf(data.mode_names.indexOf(name) + 4) }));
      chart.appendChild(svg('text', { x: W - R + 34, y: T + k * 18 + 11 }, name));
    });
    s.appendChild(chart);
    plotted['mode-names'] = Object.keys(used).join(',');
  });

  figure('scenario', function () {
    var s = section('scenario', 'Scenario');
    s.appendChild(el('p', { 'class': 'note' }, 'scenario.toml, the exact scenario this run ran (overrides included), from ' +
                     (data.scenario.file || 'the command line') + ':'));
    s.appendChild(el('pre', { 'class': 'scenario', id: 'scenario-text' }, data.scenario.text));
  });

  // What the figures drew, for anyone (or any test) checking them against the CSV files.
  var numbers = section('plotted', 'What the figures show');
  var holder = el('div', { id: 'plotted-numbers' });
  var table = el('table', null, el('tr', null, [el('th', null, 'quantity'), el('th', null, 'value')]));
  Object.keys(plotted).forEach(function (k) {
    var v = plotted[k];
    holder.setAttribute('data-' + k, v === null || v === undefined ? '' : String(v));
    table.appendChild(el('tr', null, [el('td', null, k), el('td', null, v === null || v === undefined ? '–' : String(v))]));
  });
  holder.appendChild(table);
  numbers.appendChild(holder);

  var status = document.getElementById('report-status');
  status.setAttribute('data-ready', failures.length ? 'failed' : 'yes');
  status.textContent = failures.length ? 'figures that failed: ' + failures.join(', ') : 'ready';
})();
