// The report of bench/accuracy/run.mjs: Markdown tables, an SVG plot of error
// against run time (log axes, one series per runner / integrator / setting,
// drawn here without a plotting library), the raw numbers as JSON, and the
// summary printed at the end of a run.
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';

// The table integrator's stated bound (cpp/integrate/integrate.h): each colour
// weight within kTableWeightError * (1 - zeta) of the exact one, so a piece's
// colour is within 2 kTableWeightError (1 - zeta) and a whole ray's within
// 2 kTableWeightError (the opacities (1 - zeta) of its pieces, attenuated,
// sum to at most 1; transmittance is exact).
const K_TABLE_WEIGHT_ERROR = 3e-4;
const TABLE_IMAGE_BOUND = 2 * K_TABLE_WEIGHT_ERROR; // float units, against the exact integrator
const EXACT_BOUND = 1e-4; // the contract's bound of the exact integrator, per channel

export function seriesKey(r) {
  return `${r.runner} ${r.integrator}${r.threads > 1 ? ` ${r.threads}T` : ''}${r.skipInvisible ? '' : ' noskip'}`;
}

const f = (x, d = 2) =>
  x === null || x === undefined || Number.isNaN(x) ? '–' : x !== 0 && Math.abs(x) < 10 ** -d ? x.toExponential(1) : x.toFixed(d);
const g = (x) => (x === null || x === undefined ? '–' : x >= 100 ? x.toFixed(0) : x >= 10 ? x.toFixed(1) : x.toFixed(2));
const mb = (b) => (b ? (b / 2 ** 20).toFixed(1) : '–');
const chan = (v, d) => v.map((x) => f(x, d)).join(' / ');
const pct = (x) => (x === 0 ? '0' : x < 1e-4 ? `${(100 * x).toExponential(1)}` : (100 * x).toFixed(3));

function geomean(v) {
  return Math.exp(v.reduce((a, x) => a + Math.log(x), 0) / v.length);
}

function seriesList(results) {
  const order = ['native', 'node', 'chromium'];
  const m = new Map();
  for (const r of results) {
    const k = seriesKey(r);
    if (!m.has(k)) m.set(k, []);
    m.get(k).push(r);
  }
  return [...m.entries()].sort((a, b) => order.indexOf(a[1][0].runner) - order.indexOf(b[1][0].runner));
}

/** Per series: worst errors and the time at the largest size relative to native exact. */
export function summarize(results) {
  const largest = Math.max(...results.map((r) => r.size));
  const base = new Map(
    results.filter((r) => seriesKey(r) === 'native exact').map((r) => [`${r.scene}@${r.size}`, r.medianFrameMs]),
  );
  return seriesList(results).map(([key, rows]) => {
    const big = rows.filter((r) => r.size === largest);
    const ratios = rows
      .filter((r) => base.has(`${r.scene}@${r.size}`))
      .map((r) => r.medianFrameMs / base.get(`${r.scene}@${r.size}`));
    return {
      key,
      runs: rows.length,
      maxError: Math.max(...rows.map((r) => r.error.maxAll)),
      worstMean: Math.max(...rows.map((r) => r.error.meanMax)),
      worstRms: Math.max(...rows.map((r) => r.error.rmsMax)),
      worstOff: Math.max(...rows.map((r) => r.error.offByMoreThanOne)),
      worstOffAt: rows.reduce((a, r) => (r.error.offByMoreThanOne > a.error.offByMoreThanOne ? r : a), rows[0]),
      worstAt: rows.reduce((a, r) => (r.error.maxAll > a.error.maxAll ? r : a), rows[0]),
      nonFinite: rows.reduce((a, r) => a + r.error.nonFinite + r.error.negative, 0),
      threadsUsed: Math.max(...rows.map((r) => r.threadsUsed)),
      largest,
      geoMedianMsLargest: big.length ? geomean(big.map((r) => r.medianFrameMs)) : null,
      relTime: ratios.length ? geomean(ratios) : null,
    };
  });
}

// ---------------------------------------------------------------- SVG
const COLORS = {
  exact: ['#1f5fbf', '#5b8fe0', '#0b2f6b', '#7aa6e8', '#103f8f', '#9fc0f0', '#2a6fd6', '#4d7cc4'],
  paper: ['#c0392b', '#e67e73', '#8e1f14'],
  table: ['#1e8449', '#58c184', '#0e5a2f'],
};

function marker(shape, x, y, color, hollow, title = '', s = 4.5) {
  const fill = hollow ? 'none' : color;
  const st = `fill="${fill}" stroke="${color}" stroke-width="1.4"`;
  const body = title ? `><title>${esc(title)}</title></` : '/>';
  const close = (tag) => (title ? `${body}${tag}>` : body);
  if (shape === 'circle') return `<circle cx="${x.toFixed(1)}" cy="${y.toFixed(1)}" r="${s}" ${st}${close('circle')}`;
  if (shape === 'square')
    return `<rect x="${(x - s).toFixed(1)}" y="${(y - s).toFixed(1)}" width="${2 * s}" height="${2 * s}" ${st}${close('rect')}`;
  const h = s * 1.2;
  return `<polygon points="${x.toFixed(1)},${(y - h).toFixed(1)} ${(x - h).toFixed(1)},${(y + h * 0.8).toFixed(1)} ${(x + h).toFixed(1)},${(y + h * 0.8).toFixed(1)}" ${st}${close('polygon')}`;
}

function logTicks(lo, hi) {
  const out = [];
  for (let e = Math.floor(Math.log10(lo)); e <= Math.ceil(Math.log10(hi)); e++) out.push(Number(`1e${e}`)); // exact decimal powers
  return out;
}

function esc(s) {
  return String(s).replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;');
}

/** Two panels (max and RMS error, worst channel) against median frame time. */
export function svgPlot(results, info) {
  // Colour by integrator (shades for its variants), marker by runner, hollow
  // when threads > 1 or skipping is off.
  const variants = new Map();
  const series = seriesList(results).map(([key, rows]) => {
    const r = rows[0];
    const n = variants.get(r.integrator) ?? 0;
    variants.set(r.integrator, n + 1);
    const palette = COLORS[r.integrator] ?? ['#555'];
    const style = {
      color: palette[n % palette.length],
      marker: r.runner === 'native' ? 'circle' : r.runner === 'node' ? 'square' : 'triangle',
      hollow: r.threads > 1 || !r.skipInvisible,
    };
    return { key, rows, style };
  });
  const FLOOR = 1e-4; // errors below this (in 1/255) are drawn on the floor line
  const xs = results.map((r) => r.medianFrameMs);
  const xlo = 10 ** Math.floor(Math.log10(Math.min(...xs)));
  const xhi = 10 ** Math.ceil(Math.log10(Math.max(...xs)));
  const panels = [
    { title: 'Max error (worst channel), 1/255', get: (r) => r.error.maxAll },
    { title: 'RMS error (worst channel), 1/255', get: (r) => r.error.rmsMax },
  ];
  const PW = 430,
    PH = 340,
    ML = 62,
    MT = 62,
    GAP = 70,
    LEG = 250;
  const W = ML + 2 * PW + GAP + LEG + 20,
    H = MT + PH + 64;
  const parts = [];
  parts.push(
    `<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" viewBox="0 0 ${W} ${H}" font-family="Helvetica, Arial, sans-serif" font-size="11">`,
  );
  parts.push(`<rect width="${W}" height="${H}" fill="white"/>`);
  parts.push(
    `<text x="${ML}" y="18" font-size="14" font-weight="bold">zsweep: error against the brute-force reference vs median frame time</text>`,
  );
  parts.push(
    `<text x="${ML}" y="34" fill="#444">${esc(`${info.machine.cpu}, ${info.machine.nproc} cores; ${info.sizes.join('/')} px; each point one scene at one size; ${info.date.slice(0, 10)}`)}</text>`,
  );
  panels.forEach((pn, pi) => {
    const ox = ML + pi * (PW + GAP);
    const ys = results.map((r) => Math.max(FLOOR, pn.get(r)));
    const ylo = FLOOR;
    const yhi = 10 ** Math.ceil(Math.log10(Math.max(...ys, 10)));
    const X = (x) => ox + ((Math.log10(x) - Math.log10(xlo)) / (Math.log10(xhi) - Math.log10(xlo))) * PW;
    const Y = (y) => MT + PH - ((Math.log10(Math.max(FLOOR, y)) - Math.log10(ylo)) / (Math.log10(yhi) - Math.log10(ylo))) * PH;
    parts.push(`<rect x="${ox}" y="${MT}" width="${PW}" height="${PH}" fill="none" stroke="#888"/>`);
    for (const t of logTicks(xlo, xhi)) {
      if (t < xlo || t > xhi) continue;
      parts.push(`<line x1="${X(t).toFixed(1)}" y1="${MT}" x2="${X(t).toFixed(1)}" y2="${MT + PH}" stroke="#e4e4e4"/>`);
      parts.push(`<text x="${X(t).toFixed(1)}" y="${MT + PH + 15}" text-anchor="middle">${t >= 1 ? t : t.toPrecision(1)}</text>`);
    }
    for (const t of logTicks(ylo, yhi)) {
      if (t < ylo || t > yhi) continue;
      parts.push(`<line x1="${ox}" y1="${Y(t).toFixed(1)}" x2="${ox + PW}" y2="${Y(t).toFixed(1)}" stroke="#e4e4e4"/>`);
      parts.push(
        `<text x="${ox - 5}" y="${(Y(t) + 4).toFixed(1)}" text-anchor="end">${t === FLOOR ? '≤1e-4' : t >= 1 ? t : t < 0.001 ? t.toExponential(0) : t.toPrecision(1)}</text>`,
      );
    }
    // The contract's test tolerance (2/255 max) and the 1-level line.
    /** @type {[number, string][]} */
    const lineAt =
      pi === 0
        ? [
            [2, 'contract test bound 2/255'],
            [1, '1 level'],
          ]
        : [[1, '1 level']];
    for (const [v, label] of lineAt) {
      if (v > yhi) continue;
      parts.push(
        `<line x1="${ox}" y1="${Y(v).toFixed(1)}" x2="${ox + PW}" y2="${Y(v).toFixed(1)}" stroke="#999" stroke-dasharray="4 3"/>`,
      );
      parts.push(`<text x="${ox + PW - 4}" y="${(Y(v) - 3).toFixed(1)}" text-anchor="end" fill="#777">${label}</text>`);
    }
    parts.push(`<text x="${ox + PW / 2}" y="${MT - 6}" text-anchor="middle" font-weight="bold">${esc(pn.title)}</text>`);
    parts.push(`<text x="${ox + PW / 2}" y="${MT + PH + 32}" text-anchor="middle">median frame time, ms (log)</text>`);
    for (const s of series) {
      for (const r of s.rows) {
        const title = `${s.key}, ${r.scene} ${r.size}px: ${r.medianFrameMs.toFixed(1)} ms, ${pn.get(r).toFixed(4)}/255`;
        parts.push(marker(s.style.marker, X(r.medianFrameMs), Y(pn.get(r)), s.style.color, s.style.hollow, title));
      }
    }
  });
  const lx = ML + 2 * PW + GAP + 10;
  parts.push(`<text x="${lx}" y="${MT + 4}" font-weight="bold">series</text>`);
  series.forEach((s, i) => {
    const y = MT + 22 + i * 17;
    parts.push(marker(s.style.marker, lx + 6, y - 4, s.style.color, s.style.hollow));
    parts.push(`<text x="${lx + 18}" y="${y}">${esc(s.key)}</text>`);
  });
  const ny = MT + 30 + series.length * 17;
  parts.push(`<text x="${lx}" y="${ny}" fill="#555">circle native, square WASM/Node,</text>`);
  parts.push(`<text x="${lx}" y="${ny + 14}" fill="#555">triangle WASM/Chromium; hollow:</text>`);
  parts.push(`<text x="${lx}" y="${ny + 28}" fill="#555">threads or skipping off</text>`);
  parts.push('</svg>');
  return parts.join('\n') + '\n';
}

// ---------------------------------------------------------------- Markdown
function sceneTitle(info, id) {
  return info.scenes.find((s) => s.id === id)?.title ?? id;
}

/** The stiff and extreme suite's cases (tests/cpp/test_stiff.cpp). */
function stiffSection(stiff) {
  const L = [];
  L.push('## The stiff and extreme suite');
  L.push('');
  L.push(
    `tests/cpp/test_stiff.cpp (GoogleTest, in ctest), run by this benchmark: ${stiff.cases.length} cases, ` +
      (stiff.passed ? 'every assertion held.' : `FAILED: ${stiff.failed.join(', ')}.`) +
      ' Exact integrator: "float" cases have a closed form (uniform tau and colour) and must be within 1e-4 per channel; ' +
      "the others are held to the contract tests' 2/255 max and 0.1/255 mean against the reference. The table integrator " +
      `must stay within ${TABLE_IMAGE_BOUND.toExponential(1)} of the exact one; no integrator may write NaN, Inf or a negative value. ` +
      'The paper integrator is only measured (against the closed form or the reference).',
  );
  L.push('');
  const ratio = (c) =>
    c.exactFloatBound
      ? c.exactFloatMax / c.exactFloatBound
      : c.exact8Max !== null
        ? Math.max(c.exact8Max / 2, c.exact8Mean / 0.1)
        : 0;
  const worst = stiff.cases.reduce((a, c) => (ratio(c) > ratio(a) ? c : a), stiff.cases[0]);
  const worstPaper = stiff.cases.reduce((a, c) => ((c.paperMax ?? 0) > (a.paperMax ?? 0) ? c : a), stiff.cases[0]);
  const worstTable = stiff.cases.reduce((a, c) => (c.tableVsExact > a.tableVsExact ? c : a), stiff.cases[0]);
  if (worst) {
    L.push(
      `Worst case for the exact integrator (nearest its bound): **${worst.name}**: ${worst.exact}. ` +
        `Table integrator, largest difference from exact: ${worstTable.tableVsExact.toExponential(2)} (${worstTable.name}). ` +
        `Paper integrator, worst: ${f(worstPaper.paperMax, 2)}/255 max (${worstPaper.name}).`,
    );
    L.push('');
  }
  L.push('| case | size | exact | table - exact | paper max (1/255) | paper mean (1/255) | paper >1 level (%) |');
  L.push('|---|---:|---|---:|---:|---:|---:|');
  for (const c of stiff.cases) {
    L.push(
      `| ${c.name} | ${c.width}x${c.height} | ${c.exact} | ${c.tableVsExact.toExponential(1)} | ${f(c.paperMax, 2)} | ${f(c.paperMean, 3)} | ${f(c.paperOff, 2)} |`,
    );
  }
  L.push('');
  return L;
}

export function markdown(data) {
  const { info, results, skipped } = data;
  const L = [];
  const m = info.machine;
  L.push('# Error against run time');
  L.push('');
  L.push(
    `Generated by \`npm run bench${info.quick ? ' -- --quick' : ''}\` (bench/accuracy/run.mjs) on ${info.date.slice(0, 16).replace('T', ' ')} UTC, ` +
      `commit ${info.git}${info.gitDirty ? ' with uncommitted changes in cpp/ or web/' : ''}; the run took ${(info.wallSeconds / 60).toFixed(1)} min.`,
  );
  L.push('');
  L.push(
    `Machine: ${m.cpu}, nproc ${m.nproc}, ${m.memoryGB} GB; ${m.os}; Node ${m.node}; ${m.chromium}; g++ ${m.gcc}; ${m.emscripten}. ` +
      `Load average (1 min) during the timed runs: ${f(info.loadAverage.min, 1)}..${f(info.loadAverage.max, 1)} (mean ${f(info.loadAverage.mean, 1)}) ` +
      `on ${m.nproc} cores${info.loadAverage.mean > m.nproc * 0.75 ? ': other work shared the machine, so times are inflated and noisy' : ''}.`,
  );
  L.push('');
  L.push('What is measured, for every scene, size, runner and setting:');
  L.push('');
  L.push("- **preprocess**: the core's `LoadReport.preprocess_ms` (setMesh: validation, faces, boundary, sparsification).");
  L.push(
    `- **first**: wall time of the first render() (no previous vertex order); **median**: median wall time of the following frames, each turned by ${info.rotateDegPerFrame}° about the camera's up axis, so the previous frame's vertex order is reused ("reused" counts those frames).`,
  );
  L.push(
    '- **core MB**: `RenderStats.peak_memory_bytes`; **RSS MB**: peak resident memory of the process (native and Node: the whole process; Chromium: its renderer process).',
  );
  L.push(
    '- **error** against the independent brute-force reference renderer (tests/cpp/reference: double precision geometry, long-double quadrature) on the float image, both clamped to [0,1], per channel r / g / b / a, in 1/255 units: max, mean and RMS over all pixels; **>1 level**: share of pixels with some 8-bit channel (floor(255 v + 0.5)) more than one level off.',
  );
  L.push('');
  L.push('## Summary');
  L.push('');
  const sum = summarize(results);
  L.push(
    `| series | threads used | runs | worst max err | worst mean err | worst RMS err | worst >1 level (%) | NaN/Inf/neg values | median frame at ${sum[0]?.largest ?? ''} px, geo-mean (ms) | time vs native exact |`,
  );
  L.push('|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|');
  for (const s of sum) {
    L.push(
      `| ${s.key} | ${s.threadsUsed} | ${s.runs} | ${f(s.maxError, 3)} (${s.worstAt.scene} ${s.worstAt.size}) | ${f(s.worstMean, 4)} | ${f(s.worstRms, 4)} | ${pct(s.worstOff)} (${s.worstOffAt.scene}) | ${s.nonFinite} | ${g(s.geoMedianMsLargest)} | ${s.relTime ? `${f(s.relTime, 2)}x` : '–'} |`,
    );
  }
  L.push('');
  L.push('![error against run time](error-vs-runtime.svg)');
  L.push('');

  // Order reuse between frames.
  {
    const per = info.scenes.map((sc) => {
      const rows = results.filter((r) => r.scene === sc.id);
      const later = rows.flatMap((r) => r.orderReused.slice(1));
      const sorts = rows.filter((r) => r.sortMs).flatMap((r) => r.sortMs.slice(1).map((ms, k) => [ms, r.orderReused[k + 1]]));
      const med = (v) => (v.length ? [...v].sort((a, b) => a - b)[v.length >> 1] : null);
      return {
        id: sc.id,
        share: later.length ? later.filter(Boolean).length / later.length : 0,
        reusedSort: med(sorts.filter((x) => x[1]).map((x) => x[0])),
        freshSort: med(sorts.filter((x) => !x[1]).map((x) => x[0])),
        frame: med(rows.map((r) => r.medianFrameMs)),
      };
    });
    L.push('## Order reuse between frames');
    L.push('');
    L.push(
      `Frames after the first turn the camera by ${info.rotateDegPerFrame}°. The core starts the vertex sort from the previous frame's order and keeps it when an insertion pass within a linear budget of moves sorts it (cpp/sweep/sweep.cpp); otherwise it sorts from scratch. Share of later frames that reused the order, and the median vertex-sort time of those frames (RenderStats.sort_ms) against the median frame:`,
    );
    L.push('');
    L.push('| scene | reused | sort ms, reused | sort ms, from scratch | median frame ms |');
    L.push('|---|---:|---:|---:|---:|');
    for (const p of per)
      L.push(`| ${p.id} | ${(100 * p.share).toFixed(0)}% | ${g(p.reusedSort)} | ${g(p.freshSort)} | ${g(p.frame)} |`);
    L.push('');
  }

  // Exact (and table) runs beyond the contract tests' 2/255: every such pixel listed.
  const over = results.filter((r) => r.integrator !== 'paper' && r.error.outliersAbove > 0);
  if (over.length) {
    L.push('## Exact and table beyond 2/255');
    L.push('');
    L.push(
      'Runs of the exact or table integrator with pixels more than 2/255 from the reference (the bound the contract tests use), with the first such pixels (i, j): rendered rgba vs reference rgba.',
    );
    L.push('');
    L.push('| scene | size | series | pixels > 2/255 | pixels |');
    L.push('|---|---:|---|---:|---|');
    for (const r of over) {
      const px = r.error.outliers
        .map(
          (o) =>
            `(${o.i},${o.j}) ${f(o.diff, 1)}/255: ${o.test.map((v) => v.toFixed(4)).join(' ')} vs ${o.ref.map((v) => v.toFixed(4)).join(' ')}`,
        )
        .join('; ');
      L.push(`| ${sceneTitle(info, r.scene)} | ${r.size} | ${seriesKey(r)} | ${r.error.outliersAbove} | ${px} |`);
    }
    L.push('');
    L.push(
      'The sweep snaps projected vertices for its coverage test (docs/contract-choices.md, "Snapping"), so a ray passing within a small fraction of a pixel of a silhouette edge may be counted on the other side than the exact ray; the contract allows either answer for a grazing ray, and a stiff transfer function makes the short stretch this adds or drops visible.',
    );
    L.push('');
  }

  // The paper integrator: where it fails.
  const paper = results.filter((r) => r.integrator === 'paper' && r.runner === 'native');
  if (paper.length) {
    L.push('## Where the paper integrator fails');
    L.push('');
    L.push(
      "The seed paper's closed form per segment (no breakpoint splitting), native, against the reference and against the exact integrator on the same geometry. " +
        'Its opacity update O_n = O_c + (o_c + o_n) dz / 2 (cpp/integrate/integrate.cpp, as the contract prescribes) is linear in the optical depth and clamped at 1, so it is close only while the optical depth along the whole ray stays well below 1; ' +
        'the stiff suite below shows it from tau = 1e-2 to 1e6 per unit on a closed form.',
    );
    L.push('');
    L.push('| scene | size | max err | mean err | RMS err | >1 level (%) | max vs exact |');
    L.push('|---|---:|---:|---:|---:|---:|---:|');
    for (const r of paper) {
      L.push(
        `| ${sceneTitle(info, r.scene)} | ${r.size} | ${f(r.error.maxAll, 2)} | ${f(r.error.meanMax, 3)} | ${f(r.error.rmsMax, 3)} | ${pct(r.error.offByMoreThanOne)} | ${r.vsExact ? f(r.vsExact.maxAll, 2) : '–'} |`,
      );
    }
    L.push('');
  }

  // The table integrator against its stated bound.
  const table = results.filter((r) => r.integrator === 'table' && r.vsExact);
  if (table.length) {
    const worst = Math.max(...table.map((r) => r.vsExact.maxAll / 255));
    L.push('## The table integrator against its stated bound');
    L.push('');
    L.push(
      `Stated (cpp/integrate/integrate.h): each colour weight within kTableWeightError (1 - zeta) = ${K_TABLE_WEIGHT_ERROR} (1 - zeta) of the exact one, so a ray's colour is within 2 kTableWeightError = ${TABLE_IMAGE_BOUND.toExponential(1)} (${f(TABLE_IMAGE_BOUND * 255, 3)}/255) of the exact integrator's, at any optical depth. ` +
        `Measured here, table image against the exact image of the same runner and geometry: worst ${worst.toExponential(2)} (${f(worst * 255, 4)}/255), ${worst <= TABLE_IMAGE_BOUND ? 'within' : 'OUTSIDE'} the bound. ` +
        `Against the reference its error is the exact integrator's plus this (the contract allows the exact integrator ${EXACT_BOUND}).`,
    );
    L.push('');
    const extra = table
      .map((r) => {
        const ex = results.find(
          (q) =>
            q.runner === r.runner &&
            q.scene === r.scene &&
            q.size === r.size &&
            q.integrator === 'exact' &&
            q.threads === 1 &&
            q.skipInvisible,
        );
        return ex ? r.firstFrameMs - ex.firstFrameMs : null;
      })
      .filter((x) => x !== null)
      .sort((a, b) => a - b);
    if (data.stiff?.cases.length) {
      const st = data.stiff.cases;
      const w = st.reduce((a, c) => (c.tableVsExact > a.tableVsExact ? c : a), st[0]);
      L.push(
        `Thin and thick pieces: over the ${st.length} cases of the stiff suite (optical depth per segment 1e-12 to 1e6, segments down to 4e-9 long, tau jumping by 1e8) the table image stays within ${w.tableVsExact.toExponential(2)} of the exact one (worst: ${w.name}); the suite asserts the bound on each.`,
      );
      L.push('');
    }
    if (extra.length) {
      L.push(
        `Its first frame takes a median ${f(extra[extra.length >> 1], 0)} ms longer than the exact integrator's: each process builds the table on first use (a function-local static in cpp/integrate/integrate_table.cpp, ~35k exact evaluations); later frames do not pay it.`,
      );
      L.push('');
    }
    L.push("| scene | size | runner | max vs exact (1/255) | max vs reference | RMS vs reference | exact's max vs reference |");
    L.push('|---|---:|---|---:|---:|---:|---:|');
    for (const r of table) {
      const ex = results.find(
        (q) =>
          q.runner === r.runner &&
          q.scene === r.scene &&
          q.size === r.size &&
          q.integrator === 'exact' &&
          q.threads === 1 &&
          q.skipInvisible,
      );
      L.push(
        `| ${sceneTitle(info, r.scene)} | ${r.size} | ${r.runner}${r.threads > 1 ? ` ${r.threads}T` : ''} | ${f(r.vsExact.maxAll, 4)} | ${f(r.error.maxAll, 3)} | ${f(r.error.rmsMax, 4)} | ${ex ? f(ex.error.maxAll, 3) : '–'} |`,
      );
    }
    L.push('');
  }

  if (data.stiff) L.push(...stiffSection(data.stiff));
  L.push('## Scenes');
  L.push('');
  L.push('| scene | cells | points | camera | mesh hash |');
  L.push('|---|---|---:|---|---|');
  for (const s of info.scenes) {
    const c = s.camera;
    L.push(
      `| ${s.title} (\`${s.id}\`) | ${s.cells} | ${s.points.toLocaleString('en')} | ${c.projection}${c.projection === 'perspective' ? ` ${c.fovy}°` : ''} | ${s.meshHash} |`,
    );
  }
  L.push('');
  L.push('Reference images (brute force, zsref::renderTiled = Reference::render bit for bit; computed once, then cached):');
  L.push('');
  L.push('| scene | ' + info.sizes.map((s) => `${s} px (s)`).join(' | ') + ' |');
  L.push('|---|' + info.sizes.map(() => '---:').join('|') + '|');
  for (const s of info.scenes) {
    const cells = info.sizes.map((size) => {
      const r = info.references.find((q) => q.scene === s.id && q.size === size);
      return r ? f(r.ms / 1000, 1) : '–';
    });
    L.push(`| ${s.id} | ${cells.join(' | ')} |`);
  }
  L.push('');

  L.push('## All runs');
  for (const s of info.scenes) {
    const rows = results.filter((r) => r.scene === s.id);
    if (!rows.length) continue;
    L.push('');
    L.push(`### ${s.title}`);
    L.push('');
    L.push(
      '| size | series | threads used | preprocess ms | first ms | median ms | reused | core MB | RSS MB | max err r/g/b/a | mean err r/g/b/a | RMS err r/g/b/a | >1 level (%) |',
    );
    L.push('|---:|---|---:|---:|---:|---:|---:|---:|---:|---|---|---|---:|');
    for (const r of rows) {
      const reused = r.orderReused.slice(1).filter(Boolean).length;
      L.push(
        `| ${r.size} | ${seriesKey(r)} | ${r.threadsUsed} | ${g(r.preprocessMs)} | ${g(r.firstFrameMs)} | ${g(r.medianFrameMs)} | ${reused}/${r.frames - 1} | ${mb(r.peakMemoryBytes)} | ${mb(r.maxRssBytes)} | ${chan(r.error.max, 2)} | ${chan(r.error.mean, 3)} | ${chan(r.error.rms, 3)} | ${pct(r.error.offByMoreThanOne)} |`,
      );
    }
  }
  L.push('');
  if (skipped.length) {
    L.push('## Not run');
    L.push('');
    const why = new Map();
    for (const s of skipped) {
      const k = `${s.runner}: ${s.why}`;
      why.set(k, (why.get(k) ?? 0) + 1);
    }
    for (const [k, n] of why) L.push(`- ${k} (${n} runs)`);
    L.push('');
  }
  return L.join('\n');
}

/** Writes DIR/error-vs-runtime.{md,svg} and the raw numbers to jsonPath. */
export function writeReport(data, dir, jsonPath) {
  const md = join(dir, 'error-vs-runtime.md');
  const svg = join(dir, 'error-vs-runtime.svg');
  const json = jsonPath;
  writeFileSync(md, markdown(data) + '\n');
  writeFileSync(svg, svgPlot(data.results, data.info));
  writeFileSync(
    json,
    JSON.stringify(data, (k, v) => (typeof v === 'number' && !Number.isInteger(v) ? Number(v.toPrecision(6)) : v), 1) + '\n',
  );
  return [md, svg, json];
}

export function printSummary({ info, results, skipped, stiff }) {
  const sum = summarize(results);
  const pad = (s, n) => String(s).padEnd(n);
  const padl = (s, n) => String(s).padStart(n);
  console.log('');
  console.log(
    `error against run time: ${results.length} runs, ${skipped.length} not run; ${info.machine.cpu}, ${info.machine.nproc} cores`,
  );
  console.log(
    `${pad('series', 24)}${padl('max err', 9)}${padl('RMS', 9)}${padl('>1 lvl %', 10)}${padl(`ms @${sum[0]?.largest}`, 10)}${padl('vs exact', 10)}  worst at`,
  );
  for (const s of sum) {
    console.log(
      `${pad(s.key, 24)}${padl(f(s.maxError, 3), 9)}${padl(f(s.worstRms, 4), 9)}${padl(pct(s.worstOff), 10)}${padl(g(s.geoMedianMsLargest), 10)}${padl(s.relTime ? `${f(s.relTime, 2)}x` : '–', 10)}  ${s.worstAt.scene} ${s.worstAt.size}`,
    );
  }
  console.log('(errors in 1/255 on the float image, worst channel; ms: geo-mean over scenes of the median frame)');
  if (stiff) {
    const paper = stiff.cases.reduce((a, c) => ((c.paperMax ?? 0) > (a.paperMax ?? 0) ? c : a), stiff.cases[0]);
    console.log(
      `stiff suite: ${stiff.cases.length} cases, ${stiff.passed ? 'passed' : `FAILED ${stiff.failed.join(', ')}`}; ` +
        `paper integrator worst ${f(paper?.paperMax, 1)}/255 (${paper?.name})`,
    );
  }
}
