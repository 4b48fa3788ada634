// The statistics the plots draw from the API's numbers. Pure, testable in Node.
//
// Samples arrive as quantile sketches (docs/api.md, "Distributions"): {n, mean, exact, values}.
// With `exact` the values are the whole sample, sorted; otherwise they are the sample's type-7
// quantiles at p_i = i / (values.length - 1), and everything here reads them as the quantile
// function on that grid, so a quartile (p = 0.25, 0.5, 0.75 lie on the grid) is exact either way.

// Type-7 quantile (R's and NumPy's default): linear between order statistics. On a sketch the
// same formula interpolates the quantile function between grid points.
export function quantile(sorted, p) {
  if (!sorted.length) return null;
  const h = (sorted.length - 1) * Math.min(1, Math.max(0, p));
  const lo = Math.floor(h);
  if (lo + 1 >= sorted.length) return sorted[sorted.length - 1];
  return sorted[lo] + (h - lo) * (sorted[lo + 1] - sorted[lo]);
}

// Tukey's box: quartiles, and whiskers to the most extreme values within 1.5 IQR of the box.
// Outliers (beyond the whiskers) only for exact samples: a sketch does not have them.
export function boxStats(sketch) {
  const v = sketch?.values ?? [];
  if (!v.length) return null;
  const q1 = quantile(v, 0.25);
  const median = quantile(v, 0.5);
  const q3 = quantile(v, 0.75);
  const iqr = q3 - q1;
  const lowBound = q1 - 1.5 * iqr;
  const highBound = q3 + 1.5 * iqr;
  const lowerfence = v.find((x) => x >= lowBound) ?? v[0];
  const upperfence = [...v].reverse().find((x) => x <= highBound) ?? v[v.length - 1];
  const outliers = sketch.exact ? v.filter((x) => x < lowerfence || x > upperfence) : [];
  return {
    n: sketch.n, mean: sketch.mean, min: v[0], max: v[v.length - 1],
    q1, median, q3, lowerfence, upperfence, outliers, exact: !!sketch.exact,
  };
}

// The ECDF of a sample as the fraction of `of` trials (default: the sample's size) at or below
// x. Counting over every attempted trial makes the curve end at the success rate: failed trials
// never arrive. Exact samples give the true steps (x, y) for a 'hv' line, starting at y = 0;
// a sketch gives its grid points for a linear line.
export function ecdfSteps(sketch, of = sketch?.n) {
  const v = sketch?.values ?? [];
  const n = sketch?.n ?? 0;
  if (!v.length || !of) return { x: [], y: [], shape: 'hv' };
  if (sketch.exact) {
    const x = [v[0]];
    const y = [0];
    for (let i = 0; i < v.length; i++) {
      if (i + 1 < v.length && v[i + 1] === v[i]) continue; // one step per distinct value
      x.push(v[i]);
      y.push((i + 1) / of);
    }
    return { x, y, shape: 'hv' };
  }
  const last = v.length - 1;
  return { x: [...v], y: v.map((_, i) => ((i / last) * n) / of), shape: 'linear' };
}

// z for a two-sided 95 % interval.
export const z95 = 1.959963984540054;

// Wilson score interval of k successes in n trials: {rate, lower, upper}; null without trials.
export function wilson(k, n, z = z95) {
  if (!n) return null;
  const p = k / n;
  const z2 = z * z;
  const centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const half = (z / (1 + z2 / n)) * Math.sqrt((p * (1 - p)) / n + z2 / (4 * n * n));
  return { rate: p, lower: Math.max(0, centre - half), upper: Math.min(1, centre + half) };
}

// Exact two-sided binomial test of k successes in n trials against p = 1/2: the probability of
// a split at least as uneven, 2 P(X <= min(k, n - k)) capped at 1. The sign test of `wins`
// against `losses` (ties dropped) is binomialTwoSided(wins, wins + losses); exact McNemar on the
// discordant pairs b, c is binomialTwoSided(b, b + c). Summed in log space, so n in the
// millions neither underflows nor overflows. 1 when n = 0.
export function binomialTwoSided(k, n) {
  if (!n) return 1;
  const m = Math.min(k, n - k);
  // log P(X = i) for i = 0..m; below the mode they increase, so the last is the largest.
  const terms = new Float64Array(m + 1);
  let logC = 0; // log C(n, 0)
  for (let i = 0; i <= m; i++) {
    terms[i] = logC - n * Math.LN2;
    logC += Math.log(n - i) - Math.log(i + 1);
  }
  const top = terms[m];
  let sum = 0;
  for (let i = 0; i <= m; i++) sum += Math.exp(terms[i] - top);
  return Math.min(1, 2 * Math.exp(top + Math.log(sum)));
}

export const signTest = (wins, losses) => binomialTwoSided(wins, wins + losses);
export const mcnemarExact = (aOnly, bOnly) => binomialTwoSided(aOnly, aOnly + bOnly);

// A log axis when every value is positive and they span two decades or more.
export function spansDecades(values, decades = 2) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const v of values) {
    if (!Number.isFinite(v)) continue;
    if (v <= 0) return false;
    lo = Math.min(lo, v);
    hi = Math.max(hi, v);
  }
  return lo < Infinity && hi / lo >= 10 ** decades;
}

// 'log' or 'linear' for a scale choice ('auto', 'log', 'linear'); auto looks at the values.
export function axisType(scale, values) {
  if (scale === 'log' || scale === 'linear') return scale;
  return spansDecades(values) ? 'log' : 'linear';
}
