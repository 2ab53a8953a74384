(function () {
  "use strict";
  var d = document, root = d.documentElement;
  root.classList.add("js");
  var steps = Array.prototype.slice.call(d.querySelectorAll("section.step"));
  var tabs = Array.prototype.slice.call(d.querySelectorAll("a.tab"));
  var allButton = d.getElementById("all-steps");
  var insp = d.getElementById("inspector");
  var inspBody = insp ? insp.querySelector(".inspector-body") : null;
  var current = 0, pinned = null;

  function stepOf(hash) {
    var m = /^#step[=-]([0-9]+)$/.exec(hash || "");
    if (m) { return +m[1]; }
    if (!hash || hash.length < 2) { return 0; }
    var t = d.getElementById(decodeURIComponent(hash.slice(1)));
    var s = t && t.closest ? t.closest("section.step") : null;
    return s ? steps.indexOf(s) + 1 : 0;
  }
  function select(k, focus) {
    if (!steps.length) { return; }
    k = Math.max(1, Math.min(steps.length, k || 1));
    current = k;
    var all = root.classList.contains("all");
    steps.forEach(function (s, i) { s.hidden = !all && i + 1 !== k; });
    tabs.forEach(function (t, i) {
      var on = i + 1 === k;
      t.setAttribute("aria-selected", on ? "true" : "false");
      t.tabIndex = on ? 0 : -1;
    });
    d.body.setAttribute("data-step", String(k));
    var status = d.getElementById("step-status");
    if (status) { status.textContent = "Showing step " + k + " of " + steps.length + "."; }
    if (focus && tabs[k - 1]) { tabs[k - 1].focus(); }
    try { history.replaceState(null, "", "#step=" + k); } catch (e) { return; }
  }
  var list = d.querySelector("nav.steps ol");
  if (list && steps.length) {
    list.setAttribute("role", "tablist");
    list.setAttribute("aria-label", "Steps of the walk");
    tabs.forEach(function (t, i) {
      t.setAttribute("role", "tab");
      t.setAttribute("aria-controls", steps[i].id);
      t.parentNode.setAttribute("role", "presentation");
      steps[i].setAttribute("role", "tabpanel");
      steps[i].setAttribute("aria-labelledby", t.id);
      t.addEventListener("click", function (e) { e.preventDefault(); select(i + 1, true); });
      t.addEventListener("keydown", function (e) {
        var keys = {ArrowRight: current + 1, ArrowLeft: current - 1, Home: 1,
                    End: steps.length};
        if (keys[e.key] !== undefined) { e.preventDefault(); select(keys[e.key], true); }
      });
    });
  }
  Array.prototype.forEach.call(d.querySelectorAll("a.goto"), function (a) {
    a.addEventListener("click", function (e) {
      e.preventDefault();
      select(+a.getAttribute("data-step"), true);
    });
  });
  if (allButton && steps.length) {
    allButton.hidden = false;
    allButton.addEventListener("click", function () {
      var on = !root.classList.contains("all");
      root.classList.toggle("all", on);
      allButton.setAttribute("aria-pressed", on ? "true" : "false");
      select(current);
    });
  }

  function hide() { pinned = null; if (insp) { insp.hidden = true; } }
  function show(cell, pin) {
    if (!insp || (pinned && !pin && cell !== pinned)) { return; }
    if (pin) { pinned = cell; }
    inspBody.textContent = "";
    var head = d.createElement("p");
    head.className = "inspector-head";
    head.textContent = cell.getAttribute("aria-label");
    inspBody.appendChild(head);
    var href = cell.getAttribute("href");
    var target = href ? d.getElementById(href.slice(1)) : null;
    if (target) {
      var copy = d.createElement("div");
      copy.className = "inspector-copy";
      copy.innerHTML = target.innerHTML;
      Array.prototype.forEach.call(copy.querySelectorAll("[id]"), function (x) {
        x.removeAttribute("id");
      });
      inspBody.appendChild(copy);
    }
    insp.hidden = false;
  }
  if (insp) {
    insp.querySelector(".close").addEventListener("click", hide);
    d.addEventListener("keydown", function (e) { if (e.key === "Escape") { hide(); } });
  }
  function names(g, cls) {
    return Array.prototype.map.call(g.querySelectorAll(cls), function (e) {
      return e.textContent;
    });
  }
  Array.prototype.forEach.call(d.querySelectorAll(".grid"), function (g) {
    var cells = Array.prototype.slice.call(g.querySelectorAll(".c"));
    var cols = +g.getAttribute("data-cols"), rows = names(g, ".rn"), heads = names(g, ".cn");
    var first = g.querySelector("a.c") || cells[0];
    cells.forEach(function (c, k) {
      c.tabIndex = c === first ? 0 : -1;
      if (!c.hasAttribute("aria-label")) {
        c.setAttribute("aria-label", g.getAttribute("data-matrix") + "[" +
          rows[Math.floor(k / cols)] + ", " + heads[k % cols] + "] = 0");
      }
      c.addEventListener("mouseenter", function () { show(c, false); });
      c.addEventListener("focus", function () { pinned = null; show(c, false); });
      c.addEventListener("click", function (e) { e.preventDefault(); show(c, true); });
    });
    g.addEventListener("keydown", function (e) {
      var k = cells.indexOf(e.target);
      if (k < 0) { return; }
      var r = Math.floor(k / cols), c = k % cols;
      var moves = {ArrowRight: c + 1 < cols ? k + 1 : -1, ArrowLeft: c > 0 ? k - 1 : -1,
                   ArrowDown: k + cols, ArrowUp: k - cols, Home: r * cols,
                   End: r * cols + cols - 1};
      if (moves[e.key] === undefined) { return; }
      e.preventDefault();
      var t = cells[moves[e.key]];
      if (t) { e.target.tabIndex = -1; t.tabIndex = 0; t.focus(); }
    });
  });
  function reveal(hash) {
    var k = stepOf(hash);
    if (k && k !== current) { select(k); }
    var t = /^#step[=-]/.test(hash) || hash.length < 2 ? null :
      d.getElementById(decodeURIComponent(hash.slice(1)));
    if (t) {
      for (var p = t.parentNode; p && p !== d.body; p = p.parentNode) {
        if (p.tagName === "DETAILS") { p.open = true; }
      }
      t.scrollIntoView();
    }
  }
  window.addEventListener("hashchange", function () { reveal(location.hash); });
  var start = location.hash;
  select(stepOf(start) || 1);
  if (start) { reveal(start); }
}());
