// A minimal runner for the browser tests: named checks run in order, each failure is printed
// with its error and the run continues (later checks that depend on an earlier one say so),
// and the closing line is exactly "N passed, M failed".

export function createSuite() {
  const results = [];
  return {
    async check(name, fn) {
      const t0 = Date.now();
      try {
        await fn();
        results.push({ name, ok: true });
        console.log(`ok   ${name} (${Date.now() - t0} ms)`);
        return true;
      } catch (err) {
        results.push({ name, ok: false, err });
        console.log(`FAIL ${name} (${Date.now() - t0} ms)\n     ${String(err?.stack ?? err).split('\n').slice(0, 6).join('\n     ')}`);
        return false;
      }
    },
    skip(name, why) {
      results.push({ name, ok: false, err: new Error(`not run: ${why}`) });
      console.log(`FAIL ${name}: not run: ${why}`);
    },
    summary() {
      const passed = results.filter((r) => r.ok).length;
      const failed = results.length - passed;
      console.log(`${passed} passed, ${failed} failed`);
      return failed;
    },
  };
}

export function assertEq(actual, expected, what) {
  if (JSON.stringify(actual) !== JSON.stringify(expected)) {
    throw new Error(`${what}: expected ${JSON.stringify(expected)}, got ${JSON.stringify(actual)}`);
  }
}

export function assert(cond, what) {
  if (!cond) throw new Error(what);
}
