// slungload's interactive report: the 3D player and the time plots (plotly.js).
// Data: the JSON block #slungload-data, written by slungload.report.interactive.
// Every text from the data is shown as text (textContent) or escaped for plotly.
// window.slungloadReport exposes the player's state (used by the tests).
(function () {
  "use strict";
  var started = performance.now();
  var D = JSON.parse(document.getElementById("slungload-data").textContent);
  var RUNS = D.runs;
  var shown = D.shown.slice();
  var view = D.view;
  var state = { t: 0, playing: false, speed: 1, last: null, drawn: 0 };
  var T0 = Infinity, T1 = -Infinity;
  RUNS.forEach(function (r) {
    var t = r.series.t;
    T0 = Math.min(T0, t[0]);
    T1 = Math.max(T1, t[t.length - 1]);
  });
  state.t = T0;
  var TRACES = 6; // per run in a scene: reference, quadrotor trail, load trail, body, cable, load
  var scenes = []; // {div, runs: [index...]}
  var PLOTS = [
    { title: "swing angle from the vertical", y: "swing (deg)", key: ["swing_deg"] },
    { title: "position error |p_ref - p|", y: "error (m)", key: ["error_m"] },
    { title: "cable tension", y: "tension (N)", key: ["tension_N"] },
    { title: "thrust U1, delivered", y: "U1 (N)", key: ["U1_N"] },
    { title: "torques, delivered: U2 solid, U3 dashed, U4 dotted", y: "torque (N m)",
      key: ["U2_Nm", "U3_Nm", "U4_Nm"] },
  ];
  var CONFIG = { displaylogo: false, responsive: true, showLink: false, showSendToCloud: false };

  function esc(s) { // plotly reads a few tags in its texts: show them as text
    return String(s).replace(/&/g, "&amp;").replace(/</g, "&lt;").replace(/>/g, "&gt;");
  }

  function index(r, t) { // the last sample of run r at or before t
    var ts = r.series.t, lo = 0, hi = ts.length - 1;
    if (t <= ts[0]) return 0;
    if (t >= ts[hi]) return hi;
    while (hi - lo > 1) {
      var mid = (lo + hi) >> 1;
      if (ts[mid] <= t) lo = mid; else hi = mid;
    }
    return lo;
  }

  function rotation(phi, theta, psi) { // Rz(psi) Ry(theta) Rx(phi), body to world
    var cf = Math.cos(phi), sf = Math.sin(phi), ct = Math.cos(theta), st = Math.sin(theta),
      cp = Math.cos(psi), sp = Math.sin(psi);
    return [[cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf],
            [sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf],
            [-st, ct * sf, ct * cf]];
  }

  function body(r, k) { // the arms, a nose past rotor 1 (+x) and the four rotors' discs
    var s = r.series, X = [], Y = [], Z = [];
    if (s.x[k] === null || s.phi[k] === null || s.theta[k] === null || s.psi[k] === null) {
      return [[null], [null], [null]]; // a sample the flight could not give: nothing drawn
    }
    var R = rotation(s.phi[k], s.theta[k], s.psi[k]);
    var p = [s.x[k], s.y[k], s.z[k]], a = r.arm, rr = 0.4 * r.arm;
    function put(b) {
      if (b === null) { X.push(null); Y.push(null); Z.push(null); return; }
      X.push(p[0] + R[0][0] * b[0] + R[0][1] * b[1] + R[0][2] * b[2]);
      Y.push(p[1] + R[1][0] * b[0] + R[1][1] * b[1] + R[1][2] * b[2]);
      Z.push(p[2] + R[2][0] * b[0] + R[2][1] * b[1] + R[2][2] * b[2]);
    }
    put([a + 1.6 * rr, 0, 0]); put([-a, 0, 0]); put(null);
    put([0, a, 0]); put([0, -a, 0]); put(null);
    var tips = [[a, 0], [0, a], [-a, 0], [0, -a]];
    tips.forEach(function (c) {
      for (var i = 0; i <= 16; i++) {
        var w = 2 * Math.PI * i / 16;
        put([c[0] + rr * Math.cos(w), c[1] + rr * Math.sin(w), 0]);
      }
      put(null);
    });
    return [X, Y, Z];
  }

  function cableDash(r, k) { // a slack cable is drawn dotted
    return r.series.taut[k] === 0 ? "dot" : "solid";
  }

  function moving(r, k) { // the traces that move, in the order of TRACES after the reference
    var s = r.series, n = k + 1, b = body(r, k);
    return [
      [s.x.slice(0, n), s.y.slice(0, n), s.z.slice(0, n)],
      [s.xL.slice(0, n), s.yL.slice(0, n), s.zL.slice(0, n)],
      b,
      [[s.x[k], s.xL[k]], [s.y[k], s.yL[k]], [s.z[k], s.zL[k]]],
      [[s.xL[k]], [s.yL[k]], [s.zL[k]]],
    ];
  }

  function sceneTraces(ri) {
    var r = RUNS[ri], s = r.series, k = index(r, state.t), m = moving(r, k), name = esc(r.name);
    var traces = [{ type: "scatter3d", mode: "lines", x: s.x_ref, y: s.y_ref, z: s.z_ref,
      name: name + ": reference", line: { color: r.color, width: 2, dash: "dash" },
      opacity: 0.6 }];
    var looks = [
      { mode: "lines", name: name + ": quadrotor's path", line: { color: r.color, width: 3 } },
      { mode: "lines", name: name + ": load's path", line: { color: r.color, width: 2 },
        opacity: 0.5 },
      { mode: "lines", name: name + ": quadrotor", line: { color: r.color, width: 5 } },
      { mode: "lines", name: name + ": cable", line: { color: "#666", width: 2,
        dash: cableDash(r, k) } },
      { mode: "markers", name: name + ": load", marker: { color: r.color, size: 6,
        line: { color: "#000", width: 1 } } },
    ];
    looks.forEach(function (look, i) {
      look.type = "scatter3d"; look.x = m[i][0]; look.y = m[i][1]; look.z = m[i][2];
      look.showlegend = i !== 3; // the cable needs no entry of its own
      traces.push(look);
    });
    traces[0].showlegend = true;
    return traces;
  }

  function sceneLayout(runs) {
    var box = sceneBox(runs), lo = box.min.slice(), hi = box.max.slice();
    var big = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-6);
    for (var i = 0; i < 3; i++) { // no axis thinner than a quarter of the largest: padded,
      var pad = Math.max(0.25 * big - (hi[i] - lo[i]), 0) / 2; // so the scale stays true
      lo[i] -= pad; hi[i] += pad;
    }
    var span = [0, 1, 2].map(function (i) { return hi[i] - lo[i]; });
    function axis(i, label) {
      return { range: [lo[i], hi[i]], title: { text: label }, autorange: false };
    }
    return {
      margin: { l: 0, r: 0, t: 10, b: 0 }, showlegend: true,
      legend: { x: 0, y: 1, font: { size: 10 } },
      scene: { xaxis: axis(0, "x (m)"), yaxis: axis(1, "y (m)"), zaxis: axis(2, "z (m)"),
        aspectmode: "manual", aspectratio: { x: span[0] / big, y: span[1] / big,
          z: span[2] / big }, camera: camera || undefined },
    };
  }

  function visibleRuns() {
    var out = [];
    shown.forEach(function (v, i) { if (v) out.push(i); });
    return out;
  }

  function recolor() { // the runs on view take the palette's colours in turn
    visibleRuns().forEach(function (ri, j) { RUNS[ri].color = D.colors[j % D.colors.length]; });
    document.querySelectorAll("#runs input").forEach(function (box) {
      var r = RUNS[Number(box.dataset.run)];
      box.nextSibling.style.background = box.checked ? r.color : "transparent";
    });
  }

  function sceneBox(runs) { // the boxes of the runs on view, joined
    var lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    runs.forEach(function (ri) {
      for (var i = 0; i < 3; i++) {
        lo[i] = Math.min(lo[i], RUNS[ri].box.min[i]);
        hi[i] = Math.max(hi[i], RUNS[ri].box.max[i]);
      }
    });
    if (!runs.length) return { min: [-1, -1, -1], max: [1, 1, 1] };
    return { min: lo, max: hi };
  }

  var camera = null; // the 3D view's camera, kept when the scenes are rebuilt

  function buildScenes() {
    var holder = document.getElementById("scenes");
    var lay = scenes.length ? scenes[0].div.layout : null;
    if (lay && lay.scene && lay.scene.camera) camera = lay.scene.camera;
    scenes.forEach(function (sc) { Plotly.purge(sc.div); });
    holder.textContent = "";
    scenes = [];
    recolor();
    var vis = visibleRuns();
    var groups = view === "side" ? vis.map(function (i) { return [i]; }) : [vis];
    groups.forEach(function (g, j) { // every div in place first, so each is drawn at its size
      var div = document.createElement("div");
      div.className = "scene";
      div.id = "scene-" + j;
      holder.appendChild(div);
      scenes.push({ div: div, runs: g });
    });
    scenes.forEach(function (sc) {
      var traces = [];
      sc.runs.forEach(function (ri) { traces = traces.concat(sceneTraces(ri)); });
      var layout = sceneLayout(sc.runs);
      if (view === "side") {
        layout.title = { text: esc(RUNS[sc.runs[0]].name), font: { size: 13 }, y: 0.98 };
        layout.margin.t = 30;
      }
      Plotly.newPlot(sc.div, traces, layout, CONFIG);
    });
    var note = document.getElementById("shown");
    note.textContent = RUNS.length > 1 ? vis.length + " of " + RUNS.length +
      " runs shown" + (RUNS.length > 4 ? " (at first, at most four or one group's)" : "") +
      "; tick the boxes to choose" : "";
  }

  function buildPlots() { // one figure, a row per quantity, one time axis and one cursor
    var vis = visibleRuns(), traces = [], n = PLOTS.length, gap = 0.04;
    var h = (1 - gap * (n - 1)) / n;
    var layout = {
      margin: { l: 60, r: 10, t: 40, b: 45 }, showlegend: true, hovermode: "x",
      legend: { orientation: "h", x: 0, y: 1.0, yanchor: "bottom", font: { size: 11 } },
      xaxis: { title: { text: "t (s)" }, range: [T0, T1], anchor: "y" + n },
      shapes: [{ type: "line", xref: "x", yref: "paper", x0: state.t, x1: state.t, y0: 0,
        y1: 1, line: { color: "#c00", width: 1.5 } }],
      annotations: [],
    };
    PLOTS.forEach(function (p, row) {
      var ax = row === 0 ? "y" : "y" + (row + 1), top = 1 - row * (h + gap);
      layout[row === 0 ? "yaxis" : "yaxis" + (row + 1)] = {
        domain: [top - h, top], title: { text: p.y, font: { size: 11 } } };
      layout.annotations.push({ text: p.title, xref: "paper", yref: "paper", x: 0.005,
        xanchor: "left", y: top, yanchor: "top", showarrow: false, font: { size: 12 },
        bgcolor: "rgba(255, 255, 255, 0.8)" });
      vis.forEach(function (ri) {
        var r = RUNS[ri];
        p.key.forEach(function (key, j) {
          traces.push({ type: "scatter", mode: "lines", x: r.series.t, y: r.series[key],
            xaxis: "x", yaxis: ax, name: esc(r.name), legendgroup: String(ri),
            showlegend: row === 0, hovertemplate: esc(key) + " %{y:.4g} at %{x:.2f} s",
            line: { color: r.color, width: 1.4, dash: ["solid", "dash", "dot"][j] } });
        });
      });
    });
    vis.forEach(function (ri) { // each run's slack phases, shaded in its colour
      RUNS[ri].slack.forEach(function (span) {
        layout.shapes.push({ type: "rect", xref: "x", yref: "paper", x0: span[0], x1: span[1],
          y0: 0, y1: 1, fillcolor: RUNS[ri].color, opacity: 0.15, line: { width: 0 },
          layer: "below" });
      });
    });
    Plotly.react("timeplot", traces, layout, CONFIG);
  }

  function drawScenes() {
    scenes.forEach(function (sc) {
      var x = [], y = [], z = [], dash = [], idx = [];
      sc.runs.forEach(function (ri, j) {
        var r = RUNS[ri], k = index(r, state.t), m = moving(r, k);
        m.forEach(function (xyz, i) {
          x.push(xyz[0]); y.push(xyz[1]); z.push(xyz[2]); idx.push(j * TRACES + 1 + i);
          dash.push(i === 3 ? cableDash(r, k) : "solid");
        });
      });
      if (idx.length) Plotly.restyle(sc.div, { x: x, y: y, z: z, "line.dash": dash }, idx);
    });
  }

  function drawCursor() {
    Plotly.relayout("timeplot", { "shapes[0].x0": state.t, "shapes[0].x1": state.t });
  }

  function drawClock() { // the time, and the runs on view that stopped on an event before it
    var ended = visibleRuns().filter(function (ri) {
      return RUNS[ri].stopped && state.t >= RUNS[ri].stopped.t;
    }).map(function (ri) {
      var st = RUNS[ri].stopped;
      return RUNS[ri].name + " stopped at " + st.t.toFixed(3) + " s (" + st.name + ")";
    });
    document.getElementById("clock").textContent = "t = " + state.t.toFixed(2) + " s" +
      (ended.length ? "; " + ended.join("; ") : "");
    document.getElementById("time").value = String(state.t);
  }

  function draw(withCursor) {
    drawScenes();
    if (withCursor) drawCursor();
    drawClock();
    state.drawn += 1;
  }

  var lastCursor = 0;
  function tick(now) {
    if (!state.playing) return;
    if (state.last !== null) state.t += (now - state.last) / 1000 * state.speed;
    state.last = now;
    if (state.t >= T1) { state.t = T1; pause(); draw(true); return; }
    var cursor = now - lastCursor > 100;
    if (cursor) lastCursor = now;
    draw(cursor);
    window.requestAnimationFrame(tick);
  }

  function play() {
    if (state.playing) return;
    if (state.t >= T1) state.t = T0;
    state.playing = true;
    state.last = null;
    setButton();
    window.requestAnimationFrame(tick);
  }

  function pause() {
    state.playing = false;
    setButton();
  }

  function setButton() {
    var b = document.getElementById("play");
    b.textContent = state.playing ? "\u275A\u275A pause" : "\u25B6 play";
    b.setAttribute("aria-label", state.playing ? "pause" : "play");
  }

  function seek(t) {
    state.t = Math.min(Math.max(Number(t), T0), T1);
    draw(true);
  }

  function buildRunBoxes() { // a check box per run, under its group's name
    var holder = document.getElementById("runs");
    if (RUNS.length < 2) { holder.style.display = "none"; return; }
    var sets = new Map(); // group name -> its fieldset (any name, "__proto__" included)
    RUNS.forEach(function (r, i) {
      var key = r.group || "";
      if (!sets.has(key)) {
        var set = document.createElement("fieldset");
        if (key) {
          var legend = document.createElement("legend");
          legend.textContent = key;
          set.appendChild(legend);
        }
        holder.appendChild(set);
        sets.set(key, set);
      }
      var label = document.createElement("label");
      var box = document.createElement("input");
      box.type = "checkbox"; box.checked = shown[i]; box.dataset.run = String(i);
      box.addEventListener("change", function () {
        shown[i] = box.checked;
        buildScenes(); buildPlots();
      });
      var sw = document.createElement("span");
      sw.className = "swatch";
      label.appendChild(box); label.appendChild(sw);
      label.appendChild(document.createTextNode(r.name));
      sets.get(key).appendChild(label);
    });
  }

  var slider = document.getElementById("time");
  slider.min = String(T0); slider.max = String(T1);
  slider.step = String(Math.max((T1 - T0) / 2000, 0.001));
  slider.addEventListener("input", function () { pause(); seek(slider.value); });
  document.getElementById("play").addEventListener("click", function () {
    if (state.playing) pause(); else play();
  });
  document.getElementById("speed").addEventListener("change", function (e) {
    state.speed = Number(e.target.value);
  });
  var viewBox = document.getElementById("view");
  viewBox.value = view;
  viewBox.addEventListener("change", function () { view = viewBox.value; buildScenes(); });

  buildRunBoxes();
  var t1 = performance.now();
  buildScenes();
  var t2 = performance.now();
  buildPlots();
  var t3 = performance.now();
  drawClock();

  window.slungloadReport = {
    ready: true,
    timing: { script_start_ms: started, scenes_ms: t2 - t1, plots_ms: t3 - t2,
      built_ms: performance.now() - started },
    runs: RUNS.length,
    time: function () { return state.t; },
    frame: function () { // the sample shown of the first run on view
      var vis = visibleRuns();
      return vis.length ? index(RUNS[vis[0]], state.t) : 0;
    },
    drawn: function () { return state.drawn; },
    playing: function () { return state.playing; },
    cursor: function () { return document.getElementById("timeplot").layout.shapes[0].x0; },
    span: [T0, T1],
    play: play, pause: pause, seek: seek,
  };
})();
