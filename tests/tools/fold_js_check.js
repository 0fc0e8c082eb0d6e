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
console.log(JSON.stringify({ours, rebuilt: g.faces_vertices.length, opx_lines: (opx.match(/<object class="oripa.OriLineProxy">/g) || []).length,
  edges: fold.edges_vertices.length}));
