// Read a rebo_fold FOLD file with the reference FOLD library (npm "fold") and report what it sees.
const F = require('fold');
const fs = require('fs');
const fold = JSON.parse(fs.readFileSync(process.argv[2], 'utf8'));
const ours = fold.faces_vertices.length;
const g = F.convert.deepCopy(fold);
delete g.faces_vertices;
F.convert.edges_vertices_to_vertices_vertices_sorted(g);
F.convert.vertices_vertices_to_faces_vertices(g);
// rebuild faces from the edge graph, and convert to ORIPA (.opx), as FOLD tools do
const opx = F.convert.convertTo(fold, 'opx');
// edit the edges as FOLD tools do (drop every third): every edges_... array is renumbered with them
const h = F.convert.deepCopy(fold);
F.filter.remapFieldSubset(h, 'edges', h.edges_vertices.map((_, i) => i % 3 !== 0));
console.log(JSON.stringify({ours, rebuilt: g.faces_vertices.length, opx_lines: (opx.match(/<object class="oripa.OriLineProxy">/g) || []).length,
  edges: fold.edges_vertices.length, kept_edges: h.edges_vertices.length, kept_classes: h['edges_rebo:class']}));
