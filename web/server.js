// `npm start`: serves the demo page on http://localhost:PORT/ (PORT, default 8080; 0 picks a
// free port, printed). Any static server will do; this one also sends the headers that make the
// page cross-origin isolated (so a Cancel stops the library cleanly instead of ending its
// worker) and serves the CGAL meshes fetched by scripts/fetch_data.sh under meshes/.
import { createReadStream, statSync } from 'node:fs';
import { createServer } from 'node:http';
import { extname, join, normalize, sep } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = fileURLToPath(new URL('.', import.meta.url));
const meshes = join(here, '..', '.cache', 'data', 'meshes');
const TYPES = { '.html': 'text/html; charset=utf-8', '.js': 'text/javascript', '.mjs': 'text/javascript',
  '.css': 'text/css', '.wasm': 'application/wasm', '.json': 'application/json', '.png': 'image/png' };

// The file a URL path names inside root, or null (no escaping root with ..).
function inside(root, path) {
  const file = normalize(join(root, path));
  return file === root || file.startsWith(root.endsWith(sep) ? root : root + sep) ? file : null;
}

const server = createServer((request, response) => {
  const path = decodeURIComponent(new URL(request.url, 'http://localhost').pathname);
  const file = path.startsWith('/meshes/') ? inside(meshes, path.slice('/meshes/'.length))
    : inside(here, path === '/' ? 'index.html' : path.slice(1));
  let size = -1;
  try { if (file && statSync(file).isFile()) size = statSync(file).size; } catch { size = -1; }
  if (size < 0) {
    response.writeHead(404, { 'Content-Type': 'text/plain' });
    response.end(`not found: ${path}\n`);
    return;
  }
  response.writeHead(200, {
    'Content-Type': TYPES[extname(file)] || 'application/octet-stream',
    'Content-Length': size,
    'Cross-Origin-Opener-Policy': 'same-origin',
    'Cross-Origin-Embedder-Policy': 'require-corp',
    'Cache-Control': 'no-cache',
  });
  createReadStream(file).pipe(response);
});

server.listen(Number(process.env.PORT ?? 8080), '127.0.0.1', () => {
  console.log(`meshdenoise demo: http://localhost:${server.address().port}/`);
});
