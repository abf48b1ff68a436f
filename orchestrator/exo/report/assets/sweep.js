// exocosim sweep report: sort the runs table by a column (click its heading; numbers as
// numbers), filter its rows by text.
(function () {
  "use strict";
  const table = document.getElementById("runs"), body = table.tBodies[0];
  const filter = document.getElementById("filter");
  let sortCol = -1, sortDir = 1;
  function key(td) {
    const s = td.textContent.trim(), n = Number(s);
    return s !== "" && !isNaN(n) ? [0, n] : [1, s.toLowerCase()];
  }
  Array.from(table.tHead.rows[0].cells).forEach((th, c) => {
    th.addEventListener("click", () => {
      sortDir = (sortCol === c) ? -sortDir : 1; sortCol = c;
      const rows = Array.from(body.rows);
      rows.sort((a, b) => {
        const ka = key(a.cells[c]), kb = key(b.cells[c]);
        if (ka[0] !== kb[0]) return ka[0] - kb[0];
        return (ka[1] < kb[1] ? -1 : ka[1] > kb[1] ? 1 : 0) * sortDir;
      });
      rows.forEach((r) => body.appendChild(r));
    });
  });
  filter.addEventListener("input", () => {
    const q = filter.value.trim().toLowerCase();
    Array.from(body.rows).forEach((r) => { r.hidden = q !== "" && !r.textContent.toLowerCase().includes(q); });
  });
  window.exoSweep = { rows: () => Array.from(body.rows).filter((r) => !r.hidden).length };
})();
