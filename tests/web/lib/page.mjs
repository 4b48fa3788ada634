// Page helpers shared by the checks.
import { join } from 'node:path';

// A full page load of a dashboard URL, resolved when the page has marked itself drawn
// (web/js/perf.js). Going through about:blank makes even a hash-only change a fresh load.
export async function openPage(page, base, hash, drawn, { timeout = 60_000 } = {}) {
  await page.goto('about:blank');
  await page.goto(`${base}/${hash}`);
  await page.waitForFunction((n) => document.body?.dataset.drawn === n, drawn, { timeout });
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
