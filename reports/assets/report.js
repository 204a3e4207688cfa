// The script of `beliefbench report`'s page (docs/report.md). It reads the data block the command
// wrote (#report-data), builds every section with Chart.js (inlined before this script) and plain
// DOM, and writes its outcome into #report-status: data-status="done", data-charts (charts
// built), data-charts-drawn (those whose canvas holds pixels and a data point inside the plot
// area) and data-errors (script errors), which the browser test reads.
(function () {
  'use strict';

  const status = document.getElementById('report-status');
  const errors = [];
  const charts = [];

  function writeStatus() {
    let drawn = 0;
    for (const chart of charts) {
      if (chartDrew(chart)) drawn += 1;
    }
    status.setAttribute('data-status', 'done');
    status.setAttribute('data-charts', String(charts.length));
    status.setAttribute('data-charts-drawn', String(drawn));
    status.setAttribute('data-errors', String(errors.length));
    status.textContent = '';
    if (errors.length > 0) {
      status.className = 'errors';
      status.textContent = 'The page hit ' + errors.length + ' error(s): ' + errors.join('; ');
    }
  }

  window.addEventListener('error', function (event) {
    errors.push(String(event.message));
    writeStatus();
  });

  // A chart drew when its canvas is not blank and at least one of its data points lies inside
  // the plot area (axes alone would already make the canvas non-blank).
  function chartDrew(chart) {
    const canvas = chart.canvas;
    if (canvas.width === 0 || canvas.height === 0) return false;
    const pixels = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
    let ink = false;
    for (let i = 3; i < pixels.length; i += 4) {
      if (pixels[i] !== 0) {
        ink = true;
        break;
      }
    }
    if (!ink) return false;
    const area = chart.chartArea;
    for (let d = 0; d < chart.data.datasets.length; d += 1) {
      for (const element of chart.getDatasetMeta(d).data) {
        const x = element.x;
        const y = element.y;
        if (Number.isFinite(x) && Number.isFinite(y) && x >= area.left - 1 &&
            x <= area.right + 1 && y >= area.top - 1 && y <= area.bottom + 1) {
          return true;
        }
      }
    }
    return false;
  }

  // ---- DOM and number helpers ----

  function el(tag, attrs, children) {
    const node = document.createElement(tag);
    if (attrs) {
      for (const key of Object.keys(attrs)) {
        if (key === 'text') {
          node.textContent = attrs[key];
        } else if (key === 'className') {
          node.className = attrs[key];
        } else {
          node.setAttribute(key, attrs[key]);
        }
      }
    }
    for (const child of children || []) {
      node.appendChild(typeof child === 'string' ? document.createTextNode(child) : child);
    }
    return node;
  }

  const isNum = (v) => typeof v === 'number' && Number.isFinite(v);
  const rate = (v) => (isNum(v) ? v.toFixed(4) : '–');
  const sig = (v) => (isNum(v) ? String(Number(v.toPrecision(4))) : '–');
  const fixed1 = (v) => (isNum(v) ? v.toFixed(1) : '–');
  const ratio = (v) => (isNum(v) ? v.toPrecision(4) + '×' : '–');
  function duration(ns) {
    if (!isNum(ns)) return '–';
    const units = [['s', 1e9], ['ms', 1e6], ['µs', 1e3]];
    for (const [unit, scale] of units) {
      if (ns >= scale) return Number((ns / scale).toPrecision(3)) + ' ' + unit;
    }
    return Number(ns.toPrecision(3)) + ' ns';
  }
  const interval = (low, high) => '[' + rate(low) + ', ' + rate(high) + ']';

  function colour(estimator) {
    return data.colours[estimator] || '#444444';
  }
  // `hex` (#RRGGBB) at opacity `alpha`.
  function faded(hex, alpha) {
    const n = parseInt(hex.slice(1), 16);
    return 'rgba(' + (n >> 16) + ',' + ((n >> 8) & 255) + ',' + (n & 255) + ',' + alpha + ')';
  }

  // The distinct values of key(item) in order of first appearance.
  function distinct(items, key) {
    const seen = new Map();
    for (const item of items) {
      const k = key(item);
      if (!seen.has(k)) seen.set(k, seen.size);
    }
    return Array.from(seen.keys());
  }

  function groupLabel(cell) {
    const parts = [cell.scenario, cell.noise];
    if (cell.policy) parts.push(cell.policy);
    return parts.join(' · ');
  }

  // ---- charts ----

  // Vertical interval bars: a dataset's `errorBars[i]` = {low, high} in data units for its i-th
  // point, drawn in the dataset's colour with short caps.
  const errorBarPlugin = {
    id: 'bbErrorBars',
    afterDatasetsDraw(chart) {
      const ctx = chart.ctx;
      const y = chart.scales.y;
      chart.data.datasets.forEach(function (dataset, d) {
        if (!dataset.errorBars || !chart.isDatasetVisible(d)) return;
        const meta = chart.getDatasetMeta(d);
        ctx.save();
        ctx.strokeStyle = dataset.borderColor;
        ctx.lineWidth = 1.5;
        meta.data.forEach(function (point, i) {
          const bar = dataset.errorBars[i];
          if (!bar || !isNum(bar.low) || !isNum(bar.high)) return;
          const top = y.getPixelForValue(bar.high);
          const bottom = y.getPixelForValue(bar.low);
          ctx.beginPath();
          ctx.moveTo(point.x, top);
          ctx.lineTo(point.x, bottom);
          ctx.moveTo(point.x - 4, top);
          ctx.lineTo(point.x + 4, top);
          ctx.moveTo(point.x - 4, bottom);
          ctx.lineTo(point.x + 4, bottom);
          ctx.stroke();
        });
        ctx.restore();
      });
    },
  };

  // Legend entries as filled circles, whatever shape a dataset's first point has (a cross marks
  // a broken verdict, not the estimator).
  function circleLabels(chart) {
    return Chart.defaults.plugins.legend.labels.generateLabels(chart).map(function (item) {
      item.pointStyle = 'circle';
      item.lineWidth = 1;
      return item;
    });
  }

  function addChart(parent, title, config, height) {
    const box = el('figure', {className: 'chart'}, [el('figcaption', {text: title})]);
    const holder = el('div', {className: 'canvas-holder', style: 'height:' + (height || 320) + 'px'});
    const canvas = el('canvas', {'aria-label': title, role: 'img'});
    holder.appendChild(canvas);
    box.appendChild(holder);
    parent.appendChild(box);
    config.options = Object.assign({responsive: true, maintainAspectRatio: false, animation: false},
                                   config.options || {});
    config.plugins = (config.plugins || []).concat([errorBarPlugin]);
    charts.push(new Chart(canvas, config));
  }

  // Tick labels of a logarithmic axis: the powers of ten when the axis spans more than a decade,
  // else also 2 and 5 times them; short forms ("1e-6") far from 1, so labels never crowd.
  function logTick(value, index, ticks) {
    const low = ticks[0].value;
    const high = ticks[ticks.length - 1].value;
    const mantissa = Number((value / Math.pow(10, Math.floor(Math.log10(value) + 1e-9))).toPrecision(2));
    const wide = high / low > 20;
    if (!(mantissa === 1 || (!wide && (mantissa === 2 || mantissa === 5)))) return '';
    // Over many decades, every k-th power only (about eight labels).
    const every = Math.max(1, Math.ceil(Math.log10(high / low) / 8));
    if (mantissa === 1 && Math.round(Math.log10(value)) % every !== 0) return '';
    if (value >= 1e-3 && value < 1e4) return String(Number(value.toPrecision(3)));
    return value.toExponential(0).replace('e+', 'e');
  }

  function axis(title, extra) {
    return Object.assign({title: {display: true, text: title}}, extra || {});
  }

  // A chart of points with intervals over categories: one dataset per estimator, its points
  // side by side within a category. rows: [{category, estimator, y, low, high, held}].
  function intervalChart(parent, title, rows, yTitle, yOptions, height) {
    const categories = distinct(rows, (r) => r.category);
    const estimators = distinct(rows, (r) => r.estimator);
    const width = Math.min(0.7, 0.16 * estimators.length);
    const datasets = estimators.map(function (estimator, e) {
      const offset = estimators.length === 1 ? 0 : -width / 2 + (width * e) / (estimators.length - 1);
      const mine = rows.filter((r) => r.estimator === estimator && isNum(r.y));
      return {
        label: estimator,
        data: mine.map((r) => ({x: categories.indexOf(r.category) + offset, y: r.y})),
        errorBars: mine.map((r) => ({low: r.low, high: r.high})),
        borderColor: colour(estimator),
        backgroundColor: colour(estimator),
        pointStyle: mine.map((r) => (r.held === false ? 'crossRot' : 'circle')),
        pointRadius: mine.map((r) => (r.held === false ? 7 : 4)),
        pointBorderWidth: mine.map((r) => (r.held === false ? 2.5 : 1)),
        showLine: false,
        clip: false,
      };
    });
    const tooltip = {
      callbacks: {
        title: (items) => categories[Math.round(items[0].parsed.x)],
        label: function (item) {
          const bar = item.dataset.errorBars[item.dataIndex];
          return item.dataset.label + ': ' + sig(item.parsed.y) + ' ' + '[' + sig(bar.low) + ', ' +
                 sig(bar.high) + ']';
        },
      },
    };
    // The axis spans the intervals, not only the points (Chart.js would fit the points alone).
    const ends = [];
    for (const r of rows) {
      for (const v of [r.y, r.low, r.high]) {
        if (isNum(v)) ends.push(v);
      }
    }
    const lowest = Math.min.apply(null, ends);
    const highest = Math.max.apply(null, ends);
    const pad = 0.05 * (highest - lowest || Math.abs(highest) || 1);
    const yAxis = Object.assign({suggestedMin: lowest - pad, suggestedMax: highest + pad}, yOptions || {});
    addChart(parent, title, {
      type: 'scatter',
      data: {datasets: datasets},
      options: {
        layout: {padding: {top: 10}},
        plugins: {tooltip: tooltip, legend: {position: 'top', labels: {usePointStyle: true, boxWidth: 8, boxHeight: 8, generateLabels: circleLabels}}},
        scales: {
          x: axis('', {
            type: 'linear',
            min: -0.5,
            max: categories.length - 0.5,
            grid: {display: false},
            afterBuildTicks: (scale) => {
              scale.ticks = categories.map((c, i) => ({value: i}));
            },
            ticks: {
              autoSkip: false,
              maxRotation: 40,
              callback: (value) => categories[value] !== undefined ? categories[value] : '',
            },
          }),
          y: axis(yTitle, yAxis),
        },
      },
    }, height);
  }

  // ---- sections ----

  function section(id, title, intro) {
    const node = el('section', {id: id}, [el('h2', {text: title})]);
    if (intro) node.appendChild(el('p', {className: 'intro', text: intro}));
    main.appendChild(node);
    return node;
  }

  function note(parent, text) {
    parent.appendChild(el('p', {className: 'note', text: text}));
  }

  function table(parent, headers, rows, className) {
    const head = el('thead', null, [el('tr', null, headers.map((h) => el('th', {text: h})))]);
    const body = el('tbody', null, rows.map(function (row) {
      return el('tr', null, row.map(function (cell) {
        if (cell instanceof Node) return el('td', null, [cell]);
        return el('td', {text: String(cell)});
      }));
    }));
    const wrapper = el('div', {className: 'table-wrap'}, [el('table', {className: className || ''}, [head, body])]);
    parent.appendChild(wrapper);
    return wrapper;
  }

  function verdict(held) {
    return el('span', {className: held ? 'held' : 'broken', text: held ? 'held' : 'NO'});
  }

  function guaranteeText(c) {
    if (c.guarantee === 'confidence') return 'conf ' + sig(c.level);
    return c.guarantee;
  }

  function containmentSection(results) {
    const node = section('containment', 'Containment',
        'The share of steps whose belief set contained the true state, with its 95 % ' +
        'Clopper-Pearson interval. A cross marks a cell whose estimator broke what it declares ' +
        '(a guaranteed set missed, or a confidence set fell below its level).');
    const cells = results.cells.filter((c) => c.containment && isNum(c.containment.containment_rate));
    if (cells.length === 0) {
      note(node, 'No cell has containment figures (every cell failed, or none has an estimator).');
      return;
    }
    const rows = cells.map((c) => ({
      category: groupLabel(c),
      estimator: c.estimator,
      y: c.containment.containment_rate,
      low: c.containment.ci_low,
      high: c.containment.ci_high,
      held: c.containment.guarantee_held,
    }));
    let lowest = 1;
    for (const r of rows) lowest = Math.min(lowest, isNum(r.low) ? r.low : r.y);
    // A round lower end (a multiple of 0.1) keeps the tick labels distinct.
    const min = Math.max(0, Math.floor((lowest - 0.01) * 10) / 10);
    const categories = distinct(rows, (r) => r.category);
    intervalChart(node, 'Containment rate per estimator (95 % Clopper-Pearson interval)', rows,
                  'containment rate (contained steps / steps)', {min: min, max: 1},
                  categories.length > 8 ? 420 : 340);
    const estimators = distinct(cells, (c) => c.estimator);
    const matrix = categories.map(function (category) {
      return [category].concat(estimators.map(function (estimator) {
        const cell = cells.find((c) => groupLabel(c) === category && c.estimator === estimator);
        if (!cell) return '';
        const c = cell.containment;
        const bar = el('span', {className: 'bar'}, [
          el('span', {className: 'fill', style: 'width:' + (100 * c.containment_rate).toFixed(1) + '%;background:' + colour(estimator)}),
        ]);
        return el('span', {className: 'rate-cell'}, [
          bar, el('span', {text: rate(c.containment_rate) + ' ' + interval(c.ci_low, c.ci_high) + ' '}),
          verdict(c.guarantee_held)]);
      }));
    });
    table(node, ['scenario · noise' + (results.experiment.kind === 'closed_loop' ? ' · policy' : '')]
        .concat(estimators.map((e) => e + ' (' + guaranteeText(cells.find((c) => c.estimator === e).containment) + ')')),
          matrix, 'matrix');
  }

  function traceSection(results) {
    const node = section('trace', 'Belief size over time',
        'The trace of the belief set\'s shape matrix at each step: the median over the recorded ' +
        'trials (line) and their interquartile range (band), per estimator.');
    if (!results.has_step_table) {
      note(node, 'This database (schema version ' + results.schema_version + ') has no step ' +
                 'table: rerun the suite with this beliefbench and set record_steps: N in the ' +
                 'suite file to record the first N trials of every cell.');
      return;
    }
    if (results.trace_groups.length === 0) {
      note(node, 'No steps were recorded: set record_steps: N (or true for every trial) in the ' +
                 'suite file to record the first N trials of every cell, and rerun.');
      return;
    }
    const grid = el('div', {className: 'grid'});
    node.appendChild(grid);
    for (const group of results.trace_groups) {
      const datasets = [];
      const parts = [group.scenario, group.noise];
      if (group.policy) parts.push(group.policy);
      for (const band of group.bands) {
        const c = colour(band.estimator);
        const points = (values) => band.t.map((t, i) => ({x: t, y: values[i]}));
        const low = datasets.length;
        datasets.push({label: band.estimator + ' q25', data: points(band.q25), borderWidth: 0,
                       pointRadius: 0, fill: false, bbBand: true, borderColor: c});
        datasets.push({label: band.estimator + ' q75', data: points(band.q75), borderWidth: 0,
                       pointRadius: 0, fill: low, backgroundColor: faded(c, 0.18), bbBand: true,
                       borderColor: c});
        datasets.push({label: band.estimator + ' (' + band.trials + ' trials)', data: points(band.median),
                       borderColor: c, backgroundColor: c, borderWidth: 2, pointRadius: 0,
                       fill: false});
      }
      addChart(grid, parts.join(' · '), {
        type: 'line',
        data: {datasets: datasets},
        options: {
          parsing: true,
          interaction: {mode: 'nearest', intersect: false},
          plugins: {legend: {labels: {filter: (item, chartData) => !chartData.datasets[item.datasetIndex].bbBand}}},
          scales: {
            x: axis('step t', {type: 'linear'}),
            y: axis('trace of shape matrix (median, IQR)', {type: 'logarithmic', ticks: {callback: logTick}}),
          },
        },
      }, 280);
    }
  }

  function runtimeSection(results) {
    const node = section('runtime', 'Time per step against state dimension',
        'The median wall time of one predict and update per cell, against the dimension n of the ' +
        'state, on log-log axes. Times are from one run on one machine under whatever else it ' +
        'was doing.');
    const cells = results.cells.filter((c) => c.containment && isNum(c.containment.ns_median) && c.containment.ns_median > 0);
    const withDim = cells.filter((c) => isNum(c.state_dim) && c.state_dim > 0);
    if (withDim.length === 0) {
      note(node, cells.length > 0 && results.schema_version < 2
          ? 'This database (schema version ' + results.schema_version + ') records no state ' +
            'dimensions; rerun the suite with this beliefbench.'
          : 'No cell has a per-step time and a state dimension.');
      return;
    }
    const estimators = distinct(withDim, (c) => c.estimator);
    const dims = withDim.map((c) => c.state_dim);
    const low = Math.pow(2, Math.floor(Math.log2(Math.min.apply(null, dims))) - 1);
    const high = Math.pow(2, Math.ceil(Math.log2(Math.max.apply(null, dims))) + 1);
    // Whole decades around the times, so no point sits on the frame.
    const times = withDim.map((c) => c.containment.ns_median);
    const nsLow = Math.pow(10, Math.floor(Math.log10(Math.min.apply(null, times)) - 0.05));
    const nsHigh = Math.pow(10, Math.ceil(Math.log10(Math.max.apply(null, times)) + 0.05));
    const datasets = estimators.map((estimator) => {
      const mine = withDim.filter((c) => c.estimator === estimator)
          .sort((a, b) => a.state_dim - b.state_dim);
      // A line shows the growth with n where the estimator has one cell per dimension; several
      // cells at one n (scenarios or noises) stay points, a line would zigzag between them.
      const oneCellPerDim = distinct(mine, (c) => c.state_dim).length === mine.length;
      return {
        label: estimator,
        data: mine.map((c) => ({x: c.state_dim, y: c.containment.ns_median, cell: c})),
        borderColor: colour(estimator),
        backgroundColor: faded(colour(estimator), 0.7),
        borderWidth: 1.5,
        pointRadius: 5,
        pointStyle: 'circle',
        showLine: oneCellPerDim && mine.length > 1,
      };
    });
    addChart(node, 'Median time per step (ns) against state dimension', {
      type: 'scatter',
      data: {datasets: datasets},
      options: {
        plugins: {legend: {labels: {usePointStyle: true, boxWidth: 8, boxHeight: 8}}, tooltip: {callbacks: {label: (item) => {
          const c = item.raw.cell;
          return item.dataset.label + ' on ' + groupLabel(c) + ': n = ' + c.state_dim + ', ' + duration(c.containment.ns_median);
        }}}},
        scales: {
          // Ticks at the powers of two: Chart.js puts a logarithmic axis's at 1..9 x 10^k,
          // which would leave 16, 32 and 64 unlabelled.
          x: axis('state dimension n', {type: 'logarithmic', min: low, max: high,
                                        afterBuildTicks: (scale) => {
                                          scale.ticks = [];
                                          for (let v = low; v <= high; v *= 2) scale.ticks.push({value: v});
                                        },
                                        ticks: {callback: (v) => String(v)}}),
          y: axis('median time per step (ns)', {type: 'logarithmic', min: nsLow, max: nsHigh,
                                                ticks: {callback: logTick}}),
        },
      },
    }, 340);
  }

  function closedLoopSection(results) {
    const cells = results.cells.filter((c) => c.closed_loop);
    if (cells.length === 0) return;
    const node = section('closed-loop', 'Closed loop: return and safety cost',
        'Per task and noise: the mean episode return with its 95 % Student-t interval, and the ' +
        'mean safety cost per episode, per policy and estimator ("observation" acts on the raw ' +
        'observation).');
    const groups = distinct(cells, (c) => c.scenario + ' · ' + c.noise);
    const grid = el('div', {className: 'grid'});
    node.appendChild(grid);
    for (const group of groups) {
      const mine = cells.filter((c) => c.scenario + ' · ' + c.noise === group && c.closed_loop);
      const rows = mine.map((c) => ({
        category: c.policy,
        estimator: c.estimator,
        y: c.closed_loop.return_mean,
        low: c.closed_loop.return_ci_low,
        high: c.closed_loop.return_ci_high,
      }));
      intervalChart(grid, group + ': episode return', rows, 'episode return (mean, 95 % CI)', {}, 300);
      if (mine.some((c) => isNum(c.closed_loop.cost_mean) && c.closed_loop.cost_mean > 0)) {
        const policies = distinct(mine, (c) => c.policy);
        const estimators = distinct(mine, (c) => c.estimator);
        addChart(grid, group + ': safety cost', {
          type: 'bar',
          data: {
            labels: policies,
            datasets: estimators.map((e) => ({
              label: e,
              data: policies.map((p) => {
                const cell = mine.find((c) => c.policy === p && c.estimator === e);
                return cell ? cell.closed_loop.cost_mean : null;
              }),
              backgroundColor: colour(e),
            })),
          },
          options: {scales: {x: axis('policy'), y: axis('safety cost per episode (mean)', {beginAtZero: true})}},
        }, 300);
      }
    }
    learningCurves(node, results);
    const rows = cells.filter((c) => c.closed_loop).map((c) => [
      c.scenario, c.noise, c.policy, c.estimator,
      fixed1(c.closed_loop.return_mean) + ' [' + fixed1(c.closed_loop.return_ci_low) + ', ' + fixed1(c.closed_loop.return_ci_high) + ']',
      sig(c.closed_loop.cost_mean),
      c.closed_loop.violation_episodes + ' / ' + c.closed_loop.episodes,
      String(c.closed_loop.shield_interventions),
      c.containment ? rate(c.containment.containment_rate) : '–',
    ]);
    const wrap = table(node, ['task', 'noise', 'policy', 'estimator', 'return [95 % CI]', 'cost',
                              'violation episodes', 'shield interventions', 'contained'], rows);
    wrap.classList.add('scroll');
  }

  // The learning curves of the trained policies (their curve files beside the policy files),
  // one chart per task: the training return (line) and the evaluations (dashed, with points).
  function learningCurves(node, results) {
    const curves = results.learning_curves || [];
    if (curves.length === 0) return;
    node.appendChild(el('h3', {text: 'Learning curves of the trained policies'}));
    node.appendChild(el('p', {className: 'intro', text: 'From each policy file\'s curve ' +
        '(<policy>.curve.csv beside it): the mean return of the last training episodes and the ' +
        'evaluated return, against environment steps; coloured by the estimator the policy acts on.'}));
    const grid = el('div', {className: 'grid'});
    node.appendChild(grid);
    for (const task of distinct(curves, (c) => c.task)) {
      const datasets = [];
      for (const curve of curves.filter((c) => c.task === task)) {
        const c = colour(curve.estimator);
        const points = (values) => curve.steps.map((x, i) => ({x: x, y: values[i]}));
        datasets.push({label: curve.policy + ' (training)', data: points(curve.mean_return),
                       borderColor: faded(c, 0.55), backgroundColor: c, borderWidth: 1.5,
                       pointRadius: 0, spanGaps: true});
        if (curve.eval_return.some(isNum)) {
          datasets.push({label: curve.policy + ' (evaluated)', data: points(curve.eval_return),
                         borderColor: c, backgroundColor: c, borderWidth: 2, borderDash: [5, 3],
                         pointRadius: 2.5, spanGaps: true});
        }
      }
      addChart(grid, task + ': learning curves', {
        type: 'line',
        data: {datasets: datasets},
        options: {
          scales: {x: axis('environment steps', {type: 'linear'}), y: axis('episode return')},
          plugins: {legend: {labels: {boxWidth: 14}}},
        },
      }, 340);
    }
  }

  // Every cell, sortable by any column (click its header; again to reverse).
  function cellTableSection(results) {
    const node = section('cells', 'Every cell', 'Click a column header to sort by it.');
    const columns = [
      ['#', (c) => c.index],
      ['kind', (c) => (c.kind === 'closed_loop' ? 'closed' : 'open')],
      ['scenario', (c) => c.scenario],
      ['noise', (c) => c.noise],
      ['estimator', (c) => c.estimator],
      ['policy', (c) => c.policy],
      ['n', (c) => c.state_dim],
      ['guarantee', (c) => (c.containment ? guaranteeText(c.containment) : '')],
      ['held', (c) => (c.containment ? (c.containment.guarantee_held ? 'yes' : 'NO') : '')],
      ['contained', (c) => c.containment && c.containment.containment_rate, rate],
      ['CI low', (c) => c.containment && c.containment.ci_low, rate],
      ['CI high', (c) => c.containment && c.containment.ci_high, rate],
      ['misses', (c) => c.containment && c.containment.misses],
      ['steps', (c) => c.containment && c.containment.total_steps],
      ['max dist', (c) => c.containment && c.containment.max_distance, sig],
      ['mean trace', (c) => c.containment && c.containment.mean_trace, sig],
      ['RMSE', (c) => c.containment && c.containment.rmse, sig],
      ['ns median', (c) => c.containment && c.containment.ns_median, duration],
      ['return', (c) => c.closed_loop && c.closed_loop.return_mean, fixed1],
      ['cost', (c) => c.closed_loop && c.closed_loop.cost_mean, sig],
      ['error', (c) => c.error],
    ];
    const value = (column, c) => {
      const v = column[1](c);
      return v === undefined || v === null ? null : v;
    };
    const show = (column, c) => {
      const v = value(column, c);
      if (v === null || v === '') return '–';
      return column[2] ? column[2](v) : String(v);
    };
    const head = el('tr');
    const body = el('tbody');
    let sortColumn = 0;
    let ascending = true;
    function render() {
      const sorted = results.cells.slice().sort(function (a, b) {
        const x = value(columns[sortColumn], a);
        const y = value(columns[sortColumn], b);
        if (x === null || x === '') return y === null || y === '' ? 0 : 1;  // empty last
        if (y === null || y === '') return -1;
        const order = typeof x === 'number' && typeof y === 'number' ? x - y : String(x).localeCompare(String(y));
        return ascending ? order : -order;
      });
      body.textContent = '';
      for (const c of sorted) {
        body.appendChild(el('tr', c.containment && !c.containment.guarantee_held ? {className: 'broken-row'} : null,
                            columns.map((column) => el('td', {text: show(column, c)}))));
      }
      Array.from(head.children).forEach(function (th, i) {
        th.setAttribute('aria-sort', i === sortColumn ? (ascending ? 'ascending' : 'descending') : 'none');
      });
    }
    columns.forEach(function (column, i) {
      const th = el('th', {text: column[0], tabindex: '0', title: 'sort by ' + column[0]});
      const sortHere = function () {
        ascending = sortColumn === i ? !ascending : true;
        sortColumn = i;
        render();
      };
      th.addEventListener('click', sortHere);
      th.addEventListener('keydown', (event) => { if (event.key === 'Enter') sortHere(); });
      head.appendChild(th);
    });
    const tableNode = el('table', {className: 'sortable', id: 'cell-table'}, [el('thead', null, [head]), body]);
    node.appendChild(el('div', {className: 'table-wrap scroll'}, [tableNode]));
    render();
  }

  // A falsification search (beliefbench falsify --results): its settings and findings.
  function falsificationSection(results) {
    const node = section('falsification', 'Falsification',
        'The search for the noise (inside its bounds) that puts the truth farthest outside the ' +
        'estimator\'s set: every column of its falsification row. value is the largest normalised ' +
        'distance found, at step; guarantee_broken says whether that breaks what the estimator declares.');
    const rows = results.falsification.filter(([column]) => column !== 'counterexample');
    table(node, ['column', 'value'], rows.map(([column, v]) => [column, v === null ? 'NULL' : v]),
          'metadata');
    const trajectory = results.falsification.find(([column]) => column === 'counterexample');
    if (trajectory && trajectory[1] !== null) {
      node.appendChild(el('details', null, [
        el('summary', {text: 'counterexample (the worst trajectory found, as a data file)'}),
        el('pre', {text: trajectory[1]})]));
    }
  }

  function metadataSection() {
    const node = section('metadata', 'Experiment', 'Every column of the experiment row of each ' +
                         'results database.');
    data.results.forEach(function (results, r) {
      const name = data.results.length > 1 ? (r === 0 ? 'A: ' : 'B' + (data.results.length > 2 ? r : '') + ': ') : '';
      node.appendChild(el('h3', {text: name + results.source + ' (schema version ' + results.schema_version + ')'}));
      const rows = [];
      let suiteText = null;
      for (const [column, v] of results.experiment.columns) {
        if (column === 'suite_text') {
          suiteText = v;
          continue;
        }
        rows.push([column, v === null ? 'NULL' : v]);
      }
      table(node, ['column', 'value'], rows, 'metadata');
      if (suiteText !== null) {
        node.appendChild(el('details', null, [el('summary', {text: 'suite_text (the suite file as run)'}),
                                              el('pre', {text: suiteText})]));
      }
    });
  }

  function comparisonSection(comparison) {
    const a = data.results[comparison.base];
    const b = data.results[comparison.other];
    const node = section('comparison-' + comparison.other, 'Comparison: B against A',
        'A = ' + a.source + ', B = ' + b.source + '. ' + comparison.rows.length + ' cells matched by ' +
        'scenario (task), noise, estimator and policy; ' + comparison.only_base + ' only in A, ' +
        comparison.only_other + ' only in B. Ratios are B / A. Containment shows both intervals; ' +
        'the time ratio compares two medians from different runs and is noisy (load, machine).');
    // The policy and return columns only where closed-loop cells were matched.
    const closed = comparison.rows.some((row) => row.kind === 'closed_loop');
    const rows = comparison.rows.map((row) => [
      row.scenario, row.noise, row.policy || '–', row.estimator,
      isNum(row.a.containment_rate) ? rate(row.a.containment_rate) + ' ' + interval(row.a.ci_low, row.a.ci_high) : '–',
      isNum(row.b.containment_rate) ? rate(row.b.containment_rate) + ' ' + interval(row.b.ci_low, row.b.ci_high) : '–',
      ratio(row.ratio.containment_rate),
      ratio(row.ratio.mean_trace),
      ratio(row.ratio.ns_median),
      isNum(row.a.return_mean) ? fixed1(row.a.return_mean) + ' [' + fixed1(row.a.return_ci_low) + ', ' + fixed1(row.a.return_ci_high) + ']' : '–',
      isNum(row.b.return_mean) ? fixed1(row.b.return_mean) + ' [' + fixed1(row.b.return_ci_low) + ', ' + fixed1(row.b.return_ci_high) + ']' : '–',
      ratio(row.ratio.return_mean),
    ]);
    const headers = ['scenario', 'noise', 'policy', 'estimator', 'contained A [CI]',
                     'contained B [CI]', 'B / A', 'mean trace B / A', 'ns median B / A (noisy)',
                     'return A [CI]', 'return B [CI]', 'return B / A'];
    const keep = (row) => (closed ? row : row.filter((cell, i) => i !== 2 && i < 9));
    const wrap = table(node, keep(headers), rows.map(keep));
    wrap.classList.add('scroll');
  }

  function header(results) {
    const title = 'beliefbench report: ' + results.experiment.suite_name;
    document.title = title;
    const sections = [];
    if (results.experiment.kind === 'falsify') {
      sections.push(['falsification', 'falsification']);
    } else {
      sections.push(['containment', 'containment'], ['trace', 'belief size'], ['runtime', 'time per step']);
      if (results.cells.some((c) => c.closed_loop)) sections.push(['closed-loop', 'closed loop']);
      sections.push(['cells', 'every cell']);
    }
    sections.push(['metadata', 'experiment']);
    for (const comparison of data.comparisons) sections.push(['comparison-' + comparison.other, 'comparison']);
    main.appendChild(el('header', null, [
      el('h1', {text: title}),
      el('p', {className: 'intro', text: results.experiment.description}),
      el('p', {className: 'meta', text: results.source + ' · ' + data.generator}),
      el('nav', null, sections.map(([id, label]) => el('a', {href: '#' + id, text: label}))),
    ]));
  }

  // Each section on its own: an error in one is counted and shown, and the others still draw.
  function guarded(build) {
    try {
      build();
    } catch (error) {
      errors.push(String(error && error.stack ? error.stack.split('\n')[0] : error));
    }
  }

  const main = document.getElementById('report');
  main.textContent = '';
  let data = null;
  guarded(function () {
    data = JSON.parse(document.getElementById('report-data').textContent);
  });
  if (data && typeof Chart === 'undefined') errors.push('Chart.js did not load');
  if (data && typeof Chart !== 'undefined') {
    Chart.defaults.font.family = 'system-ui, -apple-system, "Segoe UI", Roboto, sans-serif';
    Chart.defaults.color = '#222';
    const results = data.results[0];
    guarded(() => header(results));
    if (results.experiment.kind === 'falsify') {
      guarded(() => falsificationSection(results));
    } else {
      guarded(() => containmentSection(results));
      guarded(() => traceSection(results));
      guarded(() => runtimeSection(results));
      guarded(() => closedLoopSection(results));
      guarded(() => cellTableSection(results));
    }
    guarded(() => metadataSection());
    for (const comparison of data.comparisons) guarded(() => comparisonSection(comparison));
  }
  writeStatus();
})();
