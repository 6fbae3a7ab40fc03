#pragma once
// The plain script of the walkthrough page (walkthrough_page.cpp), kept apart so that the C++
// that builds the page stays readable. It reads the JSON in #wt-data and draws only the current
// step, so a trace of 10^4 steps costs one step's drawing per move. No framework, no network.

namespace mdp::lab::page_detail {

/// The script; it must not contain the CDATA end marker (it is wrapped in a CDATA section).
inline constexpr const char* kWalkthroughScript = R"JS(
(function () {
  "use strict";
  var D = JSON.parse(document.getElementById("wt-data").textContent);
  var N = D.steps.length;
  var SVGNS = "http://www.w3.org/2000/svg";
  var cur = 0, timer = null;
  var $ = function (id) { return document.getElementById(id); };

  function fmt(x) {
    if (x === null || x === undefined) return "\u2014";
    if (Math.abs(x) < 1e-12) return "0";
    var s = Number(x.toPrecision(4)).toString();
    return s.replace("-", "\u2212");
  }
  function el(tag, attrs, text) {
    var e = document.createElement(tag);
    for (var k in attrs) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    return e;
  }
  function sel(tag, attrs, text) {
    var e = document.createElementNS(SVGNS, tag);
    for (var k in attrs) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    return e;
  }

  // The heat map's scale: column 0 over every step, so colours compare across steps.
  var lo = Infinity, hi = -Infinity;
  for (var k = 0; k < N; ++k) {
    var v = D.steps[k].values;
    if (!v || !v.length) continue;
    for (var s = 0; s < v[0].length; ++s) {
      var x = v[0][s];
      if (x === null) continue;
      if (x < lo) lo = x;
      if (x > hi) hi = x;
    }
  }
  function colour(x) {
    var p = D.palette, t = hi > lo ? (x - lo) / (hi - lo) : 0.5;
    return p[Math.max(0, Math.min(p.length - 1, Math.round(t * (p.length - 1))))];
  }
  function arrowOf(action) {
    var g = D.grid;
    if (g.labels && g.labels[action] !== undefined) return g.labels[action];
    var m = g.moves[action];
    if (!m) return action;
    var key = m[0] + "," + m[1];
    var table = {"-1,0": "\u2191", "1,0": "\u2193", "0,-1": "\u2190", "0,1": "\u2192",
                 "-1,-1": "\u2196", "-1,1": "\u2197", "1,-1": "\u2199", "1,1": "\u2198",
                 "0,0": "\u2022"};
    return table[key] || action;
  }

  function drawGrid(st) {
    var g = D.grid, C = 58, svg = $("wt-grid");
    while (svg.firstChild) svg.removeChild(svg.firstChild);
    svg.setAttribute("viewBox", "0 0 " + (g.cols * C + 2) + " " + (g.rows * C + 2));
    svg.setAttribute("width", g.cols * C + 2);
    svg.setAttribute("height", g.rows * C + 2);
    var where = {};
    var hl = {};
    (st.hl || []).forEach(function (s) { hl[s] = true; });
    var words = [];
    for (var c = 0; c < g.cells.length; ++c) {
      var s = g.cells[c], r = Math.floor(c / g.cols), q = c % g.cols;
      var x0 = 1 + q * C, y0 = 1 + r * C;
      if (s < 0) {
        svg.appendChild(sel("rect", {x: x0, y: y0, width: C, height: C, fill: "#6e7781"}));
        continue;
      }
      where[s] = [x0 + C / 2, y0 + C / 2];
      var val = st.values && st.values.length ? st.values[0][s] : null;
      var fill = val === null || val === undefined ? "#eaeef2" : colour(val);
      var rect = sel("rect", {x: x0, y: y0, width: C, height: C, fill: fill,
                              stroke: "#ffffff", "stroke-width": 1});
      rect.setAttribute("data-state", s);
      svg.appendChild(rect);
      var kind = g.kinds.charAt(c);
      if (kind !== "." && kind !== "")
        svg.appendChild(sel("text", {x: x0 + 4, y: y0 + 12, "font-size": 10,
                                     fill: "#ffffff", stroke: "#1f2328", "stroke-width": 0.3},
                            kind));
      var light = val !== null && val !== undefined && hi > lo && (val - lo) / (hi - lo) > 0.6;
      svg.appendChild(sel("text", {x: x0 + C / 2, y: y0 + C / 2 - 2, "text-anchor": "middle",
                                   "font-size": 12, fill: light ? "#1f2328" : "#ffffff"},
                          fmt(val)));
      var a = st.arrows && st.arrows[s];
      if (a)
        svg.appendChild(sel("text", {x: x0 + C / 2, y: y0 + C - 8, "text-anchor": "middle",
                                     "font-size": 15, fill: light ? "#1f2328" : "#ffffff"},
                            arrowOf(a)));
      if (hl[s]) words.push(D.states[s]);
    }
    (st.hl || []).forEach(function (s) {
      var p = where[s];
      if (!p) return;
      svg.appendChild(sel("rect", {x: p[0] - C / 2 + 2, y: p[1] - C / 2 + 2, width: C - 4,
                                   height: C - 4, fill: "none", stroke: "#cf222e",
                                   "stroke-width": 4, "class": "wt-hl"}));
    });
    if (st.tr && where[st.tr[0]] && where[st.tr[1]]) {
      var a0 = where[st.tr[0]], a1 = where[st.tr[1]];
      svg.appendChild(sel("line", {x1: a0[0], y1: a0[1], x2: a1[0], y2: a1[1],
                                   stroke: "#cf222e", "stroke-width": 3,
                                   "marker-end": "url(#wt-head)", "class": "wt-tr"}));
    }
    var defs = sel("defs", {});
    var mk = sel("marker", {id: "wt-head", viewBox: "0 0 10 10", refX: 8, refY: 5,
                            markerWidth: 5, markerHeight: 5, orient: "auto"});
    mk.appendChild(sel("path", {d: "M0,0 L10,5 L0,10 z", fill: "#cf222e"}));
    defs.appendChild(mk);
    svg.insertBefore(defs, svg.firstChild);
    var alt = "Grid of " + g.rows + " by " + g.cols + " cells: heat map of " + D.columns[0] +
              " after step " + (cur + 1) + (words.length ? "; updated: " + words.join(", ") : "") +
              (st.tr ? "; transition " + D.states[st.tr[0]] + " to " + D.states[st.tr[1]] : "") +
              ". The table below lists every value.";
    svg.setAttribute("aria-label", alt);
  }

  function drawTable(st) {
    var t = $("wt-values");
    while (t.firstChild) t.removeChild(t.firstChild);
    var head = el("tr", {});
    head.appendChild(el("th", {scope: "col"}, "state"));
    D.columns.forEach(function (c) { head.appendChild(el("th", {scope: "col", "class": "num"}, c)); });
    var withArrows = st.arrows && st.arrows.length;
    if (withArrows) head.appendChild(el("th", {scope: "col"}, "greedy"));
    head.appendChild(el("th", {scope: "col"}, ""));
    var thead = el("thead", {});
    thead.appendChild(head);
    t.appendChild(thead);
    var body = el("tbody", {});
    var hl = {};
    (st.hl || []).forEach(function (s) { hl[s] = true; });
    for (var s = 0; s < D.states.length; ++s) {
      var tr = el("tr", hl[s] ? {"class": "hl"} : {});
      tr.appendChild(el("th", {scope: "row"}, D.states[s]));
      for (var c = 0; c < D.columns.length; ++c) {
        var x = st.values && st.values[c] ? st.values[c][s] : null;
        var td = el("td", {"class": "num", "data-state": s, "data-col": c,
                           "data-v": x === null || x === undefined ? "" : String(x)}, fmt(x));
        tr.appendChild(td);
      }
      if (withArrows) tr.appendChild(el("td", {}, st.arrows[s] || ""));
      tr.appendChild(el("td", {"class": "mark"}, hl[s] ? "\u25c0 " + (st.mark || "updated") : ""));
      body.appendChild(tr);
    }
    t.appendChild(body);
  }

  function show(k) {
    k = Math.max(0, Math.min(N - 1, k));
    cur = k;
    var st = D.steps[k], sec = D.sections[st.s];
    $("wt-status").textContent = "Step " + (k + 1) + " of " + N;
    $("wt-slider").value = k + 1;
    $("wt-slider").setAttribute("aria-valuetext", "step " + (k + 1) + " of " + N);
    $("wt-section").textContent = sec.heading || sec.key;
    $("wt-title").textContent = st.title;
    var step = $("wt-step");
    step.setAttribute("data-step", k + 1);
    step.setAttribute("data-section", sec.key);
    step.setAttribute("data-index", st.i);
    $("wt-computation").textContent = st.comp && st.comp.length ? st.comp.join("\n") : st.text || "";
    var code = $("wt-code");
    while (code.firstChild) code.removeChild(code.firstChild);
    sec.pseudocode.forEach(function (line, i) {
      var li = el("li", i === st.line ? {"class": "current", "aria-current": "step"} : {}, line);
      code.appendChild(li);
    });
    $("wt-code-box").hidden = sec.pseudocode.length === 0;
    var hasValues = st.values && st.values.length && D.columns.length;
    $("wt-values-box").hidden = !hasValues;
    if (hasValues) drawTable(st);
    var drawn = D.grid && hasValues;
    $("wt-drawing").hidden = !drawn;
    if (drawn) drawGrid(st);
    $("wt-first").disabled = $("wt-prev").disabled = k === 0;
    $("wt-last").disabled = $("wt-next").disabled = k === N - 1;
    try { history.replaceState(null, "", "#step=" + (k + 1)); } catch (e) { /* file: origins */ }
  }

  function stop() {
    if (timer !== null) clearInterval(timer);
    timer = null;
    $("wt-play").textContent = "\u25b6 Play";
    $("wt-play").setAttribute("aria-pressed", "false");
  }
  function play() {
    if (cur === N - 1) show(0);
    $("wt-play").textContent = "\u275a\u275a Pause";
    $("wt-play").setAttribute("aria-pressed", "true");
    timer = setInterval(function () {
      if (cur >= N - 1) { stop(); return; }
      show(cur + 1);
    }, 1000 / Number($("wt-speed").value));
  }
  function toggle() { if (timer === null) play(); else stop(); }
  function fromHash() {
    var m = /step=(\d+)/.exec(location.hash);
    return m ? Number(m[1]) - 1 : 0;
  }

  $("wt-first").addEventListener("click", function () { stop(); show(0); });
  $("wt-prev").addEventListener("click", function () { stop(); show(cur - 1); });
  $("wt-next").addEventListener("click", function () { stop(); show(cur + 1); });
  $("wt-last").addEventListener("click", function () { stop(); show(N - 1); });
  $("wt-play").addEventListener("click", toggle);
  $("wt-speed").addEventListener("change", function () { if (timer !== null) { stop(); play(); } });
  $("wt-slider").addEventListener("input", function () { stop(); show(Number(this.value) - 1); });
  window.addEventListener("hashchange", function () {
    var k = fromHash();
    if (k !== cur) show(k);
  });
  document.addEventListener("keydown", function (e) {
    var t = e.target, tag = t && t.tagName ? t.tagName.toLowerCase() : "";
    if (e.altKey || e.ctrlKey || e.metaKey) return;
    if (tag === "input" || tag === "select" || tag === "textarea") return;
    if (tag === "button" && (e.key === " " || e.key === "Enter")) return;
    if (e.key === "ArrowRight") { stop(); show(cur + 1); }
    else if (e.key === "ArrowLeft") { stop(); show(cur - 1); }
    else if (e.key === "Home") { stop(); show(0); }
    else if (e.key === "End") { stop(); show(N - 1); }
    else if (e.key === " ") toggle();
    else return;
    e.preventDefault();
  });

  $("wt-slider").max = N;
  $("wt-static").hidden = true;
  $("wt-viewer").hidden = false;
  show(fromHash());
})();
)JS";

}  // namespace mdp::lab::page_detail
