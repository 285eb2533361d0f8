// rhino graphic simulator: the executed path between samples, read off the
// trace's runs, as the Rust side's Trace::counts_at reads it. A Mark III
// runs each motor at its own speed until its own count is done, so between
// two samples the arm follows a staircase in counts, not the straight line.
// Plain script: defines rhinoExecuted(trace), used by the page's script.
var rhinoExecuted = (function () {
  'use strict';

  var LETTERS = 'ABCDEFGH';
  function letterOf(m) { return typeof m === 'number' ? LETTERS.charAt(m) : String(m); }
  function fin(v, d) { return typeof v === 'number' && isFinite(v) ? v : d; }

  // The inverse of a square matrix (rows), or null when it has none.
  function inverse(a) {
    var n = a.length, m = [], i, j, k;
    for (i = 0; i < n; i++) {
      m.push(a[i].slice());
      for (j = 0; j < n; j++) m[i].push(i === j ? 1 : 0);
    }
    for (k = 0; k < n; k++) {
      var p = k;
      for (i = k + 1; i < n; i++) if (Math.abs(m[i][k]) > Math.abs(m[p][k])) p = i;
      if (Math.abs(m[p][k]) < 1e-12) return null;
      var t = m[k]; m[k] = m[p]; m[p] = t;
      var d = m[k][k];
      for (j = 0; j < 2 * n; j++) m[k][j] /= d;
      for (i = 0; i < n; i++) {
        if (i === k || m[i][k] === 0) continue;
        var f = m[i][k];
        for (j = 0; j < 2 * n; j++) m[i][j] -= f * m[k][j];
      }
    }
    return m.map(function (row) { return row.slice(n); });
  }

  // How far a run has moved by time t: linear from its start to its end.
  function moved(r, t) {
    var s = fin(r.start, 0), e = fin(r.end, s), step = fin(r.step, 0);
    if (t <= s) return 0;
    if (t >= e) return step;
    return step * (t - s) / (e - s);
  }

  // The executed path of trace T; null when its profile cannot turn counts
  // into link angles.
  return function (T) {
    var S = T.samples, NS = S.length, robot = T.robot || {};
    var joints = robot.joints || [], motors = robot.motors || [];
    var NJ = joints.length;
    if (!NS || motors.length !== NJ || !NJ) return null;
    var coupling = motors.map(function (m) {
      var c = m.coupling || [];
      var row = [];
      for (var j = 0; j < NJ; j++) row.push(fin(c[j], 0));
      return row;
    });
    var inv = inverse(coupling);
    if (!inv) return null;
    var letters = {};
    Object.keys(T.limits || {}).forEach(function (k) { letters[k] = 1; });
    Object.keys(S[0].counts || {}).forEach(function (k) { letters[k] = 1; });
    var LET = Object.keys(letters).sort();
    var jointMotor = motors.map(function (m) { return letterOf(m.motor); });
    var perDeg = motors.map(function (m) { return fin(m.counts_per_deg, 1) || 1; });
    var gripper = robot.gripper && robot.gripper.motor != null ? letterOf(robot.gripper.motor) : null;
    function tOf(i) { return fin(S[i].t, i); }

    // The last sample done by t (its t at or before t), else the first.
    function doneBy(t) {
      var lo = 0, hi = NS;
      while (lo < hi) { var mid = (lo + hi) >> 1; if (tOf(mid) <= t) lo = mid + 1; else hi = mid; }
      return Math.max(0, lo - 1);
    }
    // The counts at t, by motor letter: those of the last sample done,
    // plus what the runs of the next two have moved (the one under way,
    // and the one after it where a motor went ahead).
    function countsAt(t) {
      var k = doneBy(t), base = S[k].counts || {}, out = {};
      LET.forEach(function (L) { out[L] = fin(base[L], 0); });
      for (var i = k + 1; i <= k + 2 && i < NS; i++) {
        var runs = S[i].runs || [];
        for (var r = 0; r < runs.length; r++) {
          var L = String(runs[r].motor);
          if (L in out) out[L] += moved(runs[r], t);
        }
      }
      return out;
    }
    // The link angles (degrees) at counts.
    function linksOf(counts) {
      var a = [], q = [];
      for (var i = 0; i < NJ; i++) a.push(fin(counts[jointMotor[i]], 0) / perDeg[i]);
      for (i = 0; i < NJ; i++) {
        var v = 0;
        for (var j = 0; j < NJ; j++) v += inv[i][j] * a[j];
        q.push(v);
      }
      return q;
    }
    // Every time the path turns (a motor starts or stops) and every
    // sample's time, in order.
    function corners() {
      var ts = [];
      for (var i = 0; i < NS; i++) {
        ts.push(tOf(i));
        var runs = S[i].runs || [];
        for (var r = 0; r < runs.length; r++) ts.push(fin(runs[r].start, 0), fin(runs[r].end, 0));
      }
      ts.sort(function (x, y) { return x - y; });
      var out = [];
      for (i = 0; i < ts.length; i++) if (!out.length || ts[i] - out[out.length - 1] > 1e-9) out.push(ts[i]);
      return out;
    }
    // The path at every corner: n points, each its time, the sample under
    // way then (the first not done), its link angles (n × joints) and its
    // tip's position by tipOf(links).
    function path(tipOf) {
      var ts = corners(), n = ts.length;
      var out = { n: n, t: new Float64Array(ts), sample: new Uint32Array(n), links: new Float64Array(n * NJ), xyz: new Float64Array(n * 3) };
      for (var i = 0; i < n; i++) {
        var t = ts[i], d = doneBy(t);
        out.sample[i] = tOf(d) >= t - 1e-9 ? d : Math.min(d + 1, NS - 1);
        var L = linksOf(countsAt(t)), p = tipOf(L);
        for (var k = 0; k < NJ; k++) out.links[i * NJ + k] = L[k];
        out.xyz[i * 3] = p[0]; out.xyz[i * 3 + 1] = p[1]; out.xyz[i * 3 + 2] = p[2];
      }
      return out;
    }
    return {
      path: path,
      letters: LET,
      gripper: gripper,
      doneBy: doneBy,
      countsAt: countsAt,
      linksOf: linksOf,
      corners: corners
    };
  };
})();
