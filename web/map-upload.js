// Opening a RouteE Compass dataset for the map: the files of its folder (or
// the files chosen one by one) are read as text, `.gz` ones through the
// browser's DecompressionStream (input and output only), and the on-demand
// module reads them (`compass_network`: which files, their rows, the errors
// naming file and line) into a network file's text, which the map then
// draws and routes like the bundled one.

import { T } from './text.js';
import { callDiagnosis } from './engine.js';

/** Files the dataset may hold as text: its CSV and TXT files, gzipped or not (the others are skipped unread). */
const TEXT_FILE = /\.(csv|txt)(\.gz)?$/i;
/** Largest file read, bytes (the project's networks are at most a million edges). */
const MAX_BYTES = 200e6;

async function textOf(file) {
  if (!/\.gz$/i.test(file.name)) return file.text();
  try {
    return await new Response(file.stream().pipeThrough(new DecompressionStream('gzip'))).text();
  } catch (e) {
    throw new Error(T.mapGunzip(file.name, e instanceof Error ? e.message : String(e)));
  }
}

/** The dataset's name: its folder's, else the common stem of the files. */
function nameOf(files) {
  const dir = files[0].webkitRelativePath && files[0].webkitRelativePath.split('/')[0];
  return dir || 'uploaded network';
}

/** Reads the chosen files into a network file's text; resolves to {name, text}. */
export async function readCompass(fileList) {
  const files = [...fileList].filter((f) => TEXT_FILE.test(f.name));
  if (!files.length) throw new Error(T.mapUploadHelp);
  const big = files.find((f) => f.size > MAX_BYTES);
  if (big) throw new Error(`${big.name}: ${big.size} bytes; the limit is ${MAX_BYTES}`);
  const texts = await Promise.all(files.map(async (f) => ({ name: f.name, text: await textOf(f) })));
  const name = nameOf(files);
  return { name, text: await callDiagnosis('compass_network', name, texts) };
}
