// "Drawn" marks: each page marks the moment its main content (plot or tables) is on screen.
// The browser test reads them to measure navigation -> drawn (docs/web.md), and people can
// read them in the devtools Performance panel.
export function markDrawn(name) {
  const mark = `mpbench:drawn:${name}`;
  performance.mark(mark);
  document.body.dataset.drawn = name;
  window.dispatchEvent(new CustomEvent('mpbench:drawn', { detail: { name, at: performance.now() } }));
  return mark;
}
