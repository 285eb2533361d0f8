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
    // sample's time, in order (for a part, from its first sample's time).
    function corners() {
      var n = NS;
      for (var i = 0; i < NS; i++) n += 2 * (S[i].runs || []).length;
      var ts = new Float64Array(n), at = 0;
      for (i = 0; i < NS; i++) {
        ts[at++] = tOf(i);
        var runs = S[i].runs || [];
        for (var r = 0; r < runs.length; r++) { ts[at++] = fin(runs[r].start, 0); ts[at++] = fin(runs[r].end, 0); }
      }
      ts.sort();
      var from = T.part ? tOf(0) : -Infinity;
      var out = [];
      for (i = 0; i < n; i++) if (ts[i] >= from && (!out.length || ts[i] - out[out.length - 1] > 1e-9)) out.push(ts[i]);
      return out;
    }
    // The samples as arrays, made once for the path: each sample's time and
    // counts (NL letters), and its runs (where each starts in the run
    // arrays; the letter's place, start, end, step).
    function tables() {
      var NL = LET.length, nr = 0, i, r;
      for (i = 0; i < NS; i++) nr += (S[i].runs || []).length;
      var tb = {
        NL: NL, t: new Float64Array(NS), base: new Float64Array(NS * NL), first: new Uint32Array(NS + 1),
        L: new Int32Array(nr), s: new Float64Array(nr), e: new Float64Array(nr), step: new Float64Array(nr),
        jm: new Int32Array(jointMotor.map(function (L) { return LET.indexOf(L); }))
      };
      var at = 0;
      for (i = 0; i < NS; i++) {
        var c = S[i].counts || {}, runs = S[i].runs || [];
        tb.t[i] = tOf(i);
        for (var l = 0; l < NL; l++) tb.base[i * NL + l] = fin(c[LET[l]], 0);
        tb.first[i] = at;
        for (r = 0; r < runs.length; r++, at++) {
          tb.L[at] = LET.indexOf(String(runs[r].motor));
          tb.s[at] = fin(runs[r].start, 0);
          tb.e[at] = fin(runs[r].end, tb.s[at]);
          tb.step[at] = fin(runs[r].step, 0);
        }
      }
      tb.first[NS] = at;
      return tb;
    }
    // The last sample done by t, on the tables' times (as doneBy).
    function doneIn(tt, t) {
      var lo = 0, hi = NS;
      while (lo < hi) { var mid = (lo + hi) >> 1; if (tt[mid] <= t) lo = mid + 1; else hi = mid; }
      return Math.max(0, lo - 1);
    }
    // countsAt(t) into cnt (by the letters' places) and the joint motors'
    // counts per degree into a, as linksOf takes them: the same sums in the
    // same order. Gives the last sample done.
    function countsInto(tb, t, cnt, a) {
      var NL = tb.NL, d = doneIn(tb.t, t), i, r, l;
      for (l = 0; l < NL; l++) cnt[l] = tb.base[d * NL + l];
      for (i = d + 1; i <= d + 2 && i < NS; i++) {
        for (r = tb.first[i]; r < tb.first[i + 1]; r++) {
          var L = tb.L[r];
          if (L < 0) continue;
          var s0 = tb.s[r], e = tb.e[r], step = tb.step[r];
          cnt[L] += t <= s0 ? 0 : t >= e ? step : step * (t - s0) / (e - s0);
        }
      }
      // (the counts are finite, so fin would leave them as they are)
      for (i = 0; i < NJ; i++) a[i] = (tb.jm[i] < 0 ? 0 : cnt[tb.jm[i]]) / perDeg[i];
      return d;
    }
    // A long program passes the same points again and again: the links and
    // the tip at each joint-counts vector seen (the same bits give the same
    // sums), for up to cap of them, in an open-addressed table.
    function memo(cap) {
      var size = 2;
      while (size < 2 * cap) size *= 2;
      var W = 2 * NJ, V = NJ + 3;
      return { cap: cap, size: size, W: W, V: V, slot: new Int32Array(size).fill(-1), keys: new Uint32Array(cap * W), vals: new Float64Array(cap * V), used: 0 };
    }
    function slotOf(m, bits) {
      var h = 0, k, W = m.W;
      for (k = 0; k < W; k++) { h = Math.imul(h ^ bits[k], -1640531535); h ^= h >>> 15; }
      h = Math.imul(h ^ (h >>> 16), -2048144789);
      h ^= h >>> 13;
      for (var at = h & (m.size - 1); ; at = (at + 1) & (m.size - 1)) {
        var e = m.slot[at];
        if (e < 0) return at;
        for (k = 0; k < W && m.keys[e * W + k] === bits[k]; k++);
        if (k === W) return at;
      }
    }
    // The path at every corner: n points, each its time, the sample under
    // way then (the first not done), its link angles (n × joints) and its
    // tip's position, which tipInto(links, xyz, at) writes into xyz[at..].
    function path(tipInto) {
      var ts = corners(), n = ts.length, tb = tables(), m = memo(Math.min(n, 1 << 18));
      var cnt = new Float64Array(tb.NL), a = new Float64Array(NJ), bits = new Uint32Array(a.buffer), q = new Array(NJ);
      var out = { n: n, t: new Float64Array(ts), sample: new Uint32Array(n), links: new Float64Array(n * NJ), xyz: new Float64Array(n * 3) };
      var links = out.links, xyz = out.xyz;
      for (var p = 0; p < n; p++) {
        var t = ts[p], d = countsInto(tb, t, cnt, a);
        out.sample[p] = tb.t[d] >= t - 1e-9 ? d : Math.min(d + 1, NS - 1);
        var at = slotOf(m, bits), e = m.slot[at], k;
        if (e >= 0) {
          for (k = 0; k < NJ; k++) links[p * NJ + k] = m.vals[e * m.V + k];
          for (k = 0; k < 3; k++) xyz[p * 3 + k] = m.vals[e * m.V + NJ + k];
          continue;
        }
        linksInto(a, q);
        for (k = 0; k < NJ; k++) links[p * NJ + k] = q[k];
        tipInto(q, xyz, p * 3);
        if (m.used < m.cap) {
          e = m.used++;
          m.slot[at] = e;
          for (k = 0; k < m.W; k++) m.keys[e * m.W + k] = bits[k];
          for (k = 0; k < NJ; k++) m.vals[e * m.V + k] = q[k];
          for (k = 0; k < 3; k++) m.vals[e * m.V + NJ + k] = xyz[p * 3 + k];
        }
      }
      return out;
    }
    // The links from the joint motors' counts per degree, as linksOf.
    function linksInto(a, q) {
      for (var i = 0; i < NJ; i++) {
        var v = 0;
        for (var j = 0; j < NJ; j++) v += inv[i][j] * a[j];
        q[i] = v;
      }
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
