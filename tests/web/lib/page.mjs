// Page helpers shared by the checks.
import { join } from 'node:path';

// A full page load of a dashboard URL, resolved when the page has marked itself drawn
// (web/js/perf.js). Going through about:blank makes even a hash-only change a fresh load.
export async function openPage(page, base, hash, drawn, { timeout = 60_000 } = {}) {
  await page.goto('about:blank');
  // 'commit': the page's own drawn mark is what counts, not the load event (which also waits
  // for scripts the page adds later, such as Plotly on pages that draw tables first).
  await page.goto(`${base}/${hash}`, { waitUntil: 'commit', timeout });
  try {
    await page.waitForFunction((n) => document.body?.dataset.drawn === n, drawn, { timeout });
  } catch {
    throw new Error(`${hash}: the ${drawn} page was not drawn within ${timeout / 1000} s`);
  }
  return page.evaluate((n) => performance.getEntriesByName(`mpbench:drawn:${n}`)[0]?.startTime ?? null, drawn);
}

export async function shot(page, artifacts, name, target = null) {
  const path = join(artifacts, `${name}.png`);
  if (target) await page.locator(target).screenshot({ path });
  else await page.screenshot({ path, fullPage: true });
  return path;
}

// {data-key: {text, value}} of every keyed cell under a selector.
export const keyedCells = (page, selector) =>
  page.$$eval(`${selector} [data-key]`, (cells) =>
    Object.fromEntries(cells.map((c) => [c.dataset.key, { text: c.textContent, value: c.dataset.value ?? null, best: c.classList.contains('best') }])));
