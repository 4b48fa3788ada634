// Renders a table model (header rows + body rows of cells) into a <table>. Every cell with a
// key gets data-key and data-value, which is what the browser test compares with the API.
import { h } from '../dom.js';

export function renderTable(model, { className = 'data', empty = 'No data.' } = {}) {
  if (!model.rows.length) return h('p', { class: 'empty' }, empty);
  const thead = h(
    'thead',
    {},
    model.header.map((row) =>
      h('tr', {}, row.map((c) => h('th', { colspan: c.colspan, rowspan: c.rowspan }, c.text))),
    ),
  );
  const tbody = h(
    'tbody',
    {},
    model.rows.map((row) =>
      h('tr', { class: row.lead ? 'group-start' : null }, [
        row.lead ? h('th', { rowspan: row.lead.rowspan, scope: 'rowgroup' }, row.lead.text) : null,
        ...row.cells.map((c) =>
          h(
            'td',
            {
              class: c.best ? 'best' : null,
              title: c.title,
              'data-key': c.key,
              'data-value': c.value === undefined ? undefined : String(c.value),
            },
            c.text,
          ),
        ),
      ]),
    ),
  );
  return h('table', { class: className }, [thead, tbody]);
}
