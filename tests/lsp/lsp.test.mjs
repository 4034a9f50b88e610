// `improv lsp` driven as an editor drives it: vscode-jsonrpc (a devDependency of web/) over the
// process's standard input and output, none of this project's code. Every request the server
// offers, on the bundled examples; misspelled names give diagnostics at their line and column
// with a "did you mean"; malformed frames and JSON get an error response and the server answers
// the next request; `exit` ends the process.
//
// Environment: IMPROV_BINARY (the improv command), IMPROV_SOURCE_DIR (the repository: its
// examples/ and web/node_modules).

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { createRequire } from 'node:module';

const source = process.env.IMPROV_SOURCE_DIR;
const binary = process.env.IMPROV_BINARY;
assert.ok(source && binary, 'IMPROV_SOURCE_DIR and IMPROV_BINARY must be set');
const require = createRequire(join(source, 'web', 'package.json'));
const rpc = require('vscode-jsonrpc/node');

const examples = join(source, 'examples');
const uriOf = (name) => pathToFileURL(join(examples, name)).href;
const textOf = (name) => readFileSync(join(examples, name), 'utf8');

let server, connection, exited;
const loggedErrors = []; // what vscode-jsonrpc logs: responses without an id (frame errors)
const published = new Map(); // uri -> the last diagnostics published for it
const waiters = [];

// The next diagnostics published for `uri` after `action` runs.
function diagnosticsAfter(uri, action) {
  const promise = new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`no diagnostics for ${uri}`)), 10000);
    waiters.push({ uri, resolve: (d) => { clearTimeout(timer); resolve(d); } });
  });
  action();
  return promise;
}

function open(uri, text, version = 1) {
  return diagnosticsAfter(uri, () => connection.sendNotification('textDocument/didOpen', {
    textDocument: { uri, languageId: 'improv', version, text },
  }));
}

function change(uri, text, version) {
  return diagnosticsAfter(uri, () => connection.sendNotification('textDocument/didChange', {
    textDocument: { uri, version }, contentChanges: [{ text }],
  }));
}

// The LSP position (0-based line, UTF-16 column) of the `nth` occurrence of `needle`, plus
// `offset` characters.
function positionOf(text, needle, { nth = 0, offset = 1 } = {}) {
  let at = -1;
  for (let i = 0; i <= nth; ++i) {
    at = text.indexOf(needle, at + 1);
    assert.ok(at >= 0, `${needle} (${nth}) not found`);
  }
  const lines = text.slice(0, at).split('\n');
  return { line: lines.length - 1, character: lines[lines.length - 1].length + offset };
}

// `text` with `edits` (TextEdit[]) applied, the last first.
function applyEdits(text, edits) {
  const offsetOf = ({ line, character }) => {
    const lines = text.split('\n');
    let offset = 0;
    for (let i = 0; i < line; ++i) offset += lines[i].length + 1;
    return offset + character;
  };
  const sorted = [...edits].sort((a, b) => offsetOf(b.range.start) - offsetOf(a.range.start));
  for (const edit of sorted) {
    text = text.slice(0, offsetOf(edit.range.start)) + edit.newText + text.slice(offsetOf(edit.range.end));
  }
  return text;
}

const errorsOf = (diagnostics) => diagnostics.filter((d) => d.severity === 1);

before(async () => {
  server = spawn(binary, ['lsp'], { cwd: source, stdio: ['pipe', 'pipe', 'inherit'] });
  exited = new Promise((resolve) => server.on('exit', (code) => resolve(code)));
  const logger = {
    error: (message) => loggedErrors.push(message),
    warn: () => {}, info: () => {}, log: () => {},
  };
  connection = rpc.createMessageConnection(
    new rpc.StreamMessageReader(server.stdout), new rpc.StreamMessageWriter(server.stdin), logger);
  connection.onNotification('textDocument/publishDiagnostics', ({ uri, diagnostics }) => {
    published.set(uri, diagnostics);
    const index = waiters.findIndex((w) => w.uri === uri);
    if (index >= 0) waiters.splice(index, 1)[0].resolve(diagnostics);
  });
  connection.listen();
  const result = await connection.sendRequest('initialize', {
    processId: process.pid, rootUri: pathToFileURL(source).href, capabilities: {},
  });
  const capabilities = result.capabilities;
  assert.equal(capabilities.textDocumentSync.change, 1);
  for (const provider of ['documentSymbolProvider', 'documentFormattingProvider',
    'definitionProvider', 'referencesProvider', 'renameProvider', 'hoverProvider']) {
    assert.ok(capabilities[provider], provider);
  }
  assert.ok(capabilities.completionProvider);
  await connection.sendNotification('initialized', {});
});

after(async () => {
  if (server.exitCode === null) server.kill('SIGKILL');
});

test('every bundled example opens without errors', async () => {
  for (const name of ['joke.improv', 'gestures.improv', 'rock-paper-scissors.improv',
    'greeting.improv', 'tray.improv', 'wander.improv', 'courage.improv', 'eat-dinner.improv',
    'curtain-call.improv', 'whos-interesting.improv']) {
    const diagnostics = await open(uriOf(name), textOf(name));
    assert.deepEqual(errorsOf(diagnostics), [], name);
  }
});

test('a misspelled name is an error at its line and column, with "did you mean"', async () => {
  const uri = uriOf('joke-misspelled.improv'); // not on disk: the editor's text is what counts
  const text = textOf('joke.improv').replace('do "Laugh" for 3 seconds', 'do "Laughh" for 3 seconds');
  const diagnostics = errorsOf(await open(uri, text));
  assert.equal(diagnostics.length, 1, JSON.stringify(diagnostics));
  const start = positionOf(text, '"Laughh"', { offset: 0 });
  assert.deepEqual(diagnostics[0].range.start, start);
  assert.deepEqual(diagnostics[0].range.end, { line: start.line, character: start.character + 8 });
  assert.match(diagnostics[0].message, /did you mean "Laugh"\?/);
  // Fixed by a change: the diagnostics go.
  assert.deepEqual(errorsOf(await change(uri, textOf('joke.improv'), 2)), []);
  // A name after non-ASCII text: columns count UTF-16 units, not bytes.
  const accented = 'define PLACE "Café" at 0 0 0\ndefine ACTOR "Ann" { at "Café" starts with { "Grëet" } }\n';
  const [misspelled] = errorsOf(await change(uri, accented, 3));
  assert.deepEqual(misspelled.range.start, positionOf(accented, '"Grëet"', { offset: 0 }));
  await connection.sendNotification('textDocument/didClose', { textDocument: { uri } });
});

test('an open included file stands in for the one on disk', async () => {
  const gestures = uriOf('gestures.improv');
  const renamed = textOf('gestures.improv').replace('define ACTION "Laugh"', 'define ACTION "Chuckle"');
  // A change to the included file publishes the including one's diagnostics again.
  const joke = uriOf('joke.improv');
  const diagnostics = errorsOf(await diagnosticsAfter(joke, () => change(gestures, renamed, 2)));
  assert.ok(diagnostics.some((d) => /"Laugh"/.test(d.message)), JSON.stringify(diagnostics));
  assert.deepEqual(errorsOf(await diagnosticsAfter(joke, () => change(gestures, textOf('gestures.improv'), 3))), []);
  assert.deepEqual(errorsOf(await change(joke, textOf('joke.improv'), 3)), []);
});

test('document symbols are the declarations', async () => {
  const symbols = await connection.sendRequest('textDocument/documentSymbol', {
    textDocument: { uri: uriOf('joke.improv') },
  });
  const byName = new Map(symbols.map((s) => [s.name, s]));
  assert.equal(byName.get('Izzy').kind, 5);
  assert.equal(byName.get('Izzy').detail, 'actor');
  assert.equal(byName.get('Tell Joke').detail, 'script');
  assert.equal(byName.get('BEHAVIOR').detail, 'group');
  assert.equal(byName.get('center').detail, 'place');
  assert.equal(byName.get('feelings toward player').detail, 'decision rule');
  const text = textOf('joke.improv');
  assert.deepEqual(byName.get('Tell Joke').selectionRange.start,
    positionOf(text, 'define SCRIPT "Tell Joke"', { offset: 14 }));
  const actions = await connection.sendRequest('textDocument/documentSymbol', {
    textDocument: { uri: uriOf('gestures.improv') },
  });
  assert.ok(actions.some((s) => s.name === 'Stand' && s.detail === 'action'));
});

test('formatting gives the canonical text, and refuses a file with errors', async () => {
  const uri = uriOf('format-me.improv');
  const messy = '-- a place\ndefine   PLACE "door"  at 1 0 2\n\n\n\ndefine ACTOR "Ann" {at "door"   "mood" is .5}\n';
  await open(uri, messy);
  const edits = await connection.sendRequest('textDocument/formatting', {
    textDocument: { uri }, options: { tabSize: 2, insertSpaces: true },
  });
  assert.equal(edits.length, 1);
  const formatted = applyEdits(messy, edits);
  assert.match(formatted, /^-- a place\ndefine PLACE "door" at 1 0 2\n/);
  assert.deepEqual(errorsOf(await change(uri, formatted, 2)), []);
  const again = await connection.sendRequest('textDocument/formatting', {
    textDocument: { uri }, options: { tabSize: 2, insertSpaces: true },
  });
  assert.deepEqual(again, []);
  // Every example formats, or is refused for a comment the canonical text has no place for.
  for (const name of ['joke.improv', 'gestures.improv', 'rock-paper-scissors.improv']) {
    try {
      const result = await connection.sendRequest('textDocument/formatting', {
        textDocument: { uri: uriOf(name) }, options: { tabSize: 2, insertSpaces: true },
      });
      assert.ok(Array.isArray(result), name);
    } catch (error) {
      assert.match(error.message, /cannot format/, name);
    }
  }
  await change(uri, 'define PLACE "door" at', 3);
  await assert.rejects(connection.sendRequest('textDocument/formatting', {
    textDocument: { uri }, options: { tabSize: 2, insertSpaces: true },
  }), /1:/);
});

test('definition finds a name\'s declaration, in this file or an included one', async () => {
  const text = textOf('joke.improv');
  const uri = uriOf('joke.improv');
  const here = await connection.sendRequest('textDocument/definition', {
    textDocument: { uri }, position: positionOf(text, '"Tell Joke"'),
  });
  assert.equal(here.length, 1);
  assert.equal(here[0].uri, uri);
  assert.deepEqual(here[0].range.start, positionOf(text, 'define SCRIPT "Tell Joke"', { offset: 14 }));
  const there = await connection.sendRequest('textDocument/definition', {
    textDocument: { uri }, position: positionOf(text, '"Stand"'),
  });
  assert.equal(there.length, 1);
  assert.equal(there[0].uri, uriOf('gestures.improv'));
  assert.equal(there[0].range.start.line, positionOf(textOf('gestures.improv'), 'define ACTION "Stand"').line);
  const rule = await connection.sendRequest('textDocument/definition', {
    textDocument: { uri }, position: positionOf(text, '"feelings toward player"'),
  });
  assert.equal(rule[0].range.start.line, positionOf(text, 'define DECISION_RULE "feelings toward player"').line);
  const nothing = await connection.sendRequest('textDocument/definition', {
    textDocument: { uri }, position: { line: 0, character: 0 },
  });
  assert.equal(nothing, null);
});

test('references and rename cover every use of a name', async () => {
  const text = textOf('joke.improv');
  const uri = uriOf('joke.improv');
  const references = await connection.sendRequest('textDocument/references', {
    textDocument: { uri }, position: positionOf(text, '"Listen To Joke"'),
    context: { includeDeclaration: true },
  });
  const count = text.split('"Listen To Joke"').length - 1;
  assert.equal(references.length, count);
  const uses = await connection.sendRequest('textDocument/references', {
    textDocument: { uri }, position: positionOf(text, '"Listen To Joke"'),
    context: { includeDeclaration: false },
  });
  assert.equal(uses.length, count - 1);

  const edit = await connection.sendRequest('textDocument/rename', {
    textDocument: { uri }, position: positionOf(text, '"Tell Joke"'), newName: 'Tell A Joke',
  });
  const edits = edit.changes[uri];
  assert.equal(edits.length, text.split('"Tell Joke"').length - 1);
  const renamed = applyEdits(text, edits);
  assert.ok(!renamed.includes('"Tell Joke"'));
  assert.deepEqual(errorsOf(await change(uri, renamed, 10)), []);
  // A name used in an included file is renamed there too.
  const across = await connection.sendRequest('textDocument/rename', {
    textDocument: { uri }, position: positionOf(renamed, '"Stand"'), newName: 'Stand Still',
  });
  assert.ok(across.changes[uriOf('gestures.improv')].length >= 1);
  assert.ok(across.changes[uri].length >= 1);
  await change(uri, text, 11);
});

test('a bare name is renamed bare, or quoted when the new name would read as a keyword', async () => {
  const uri = pathToFileURL(join(examples, 'bare-names-scratch.improv')).href;  // never on disk
  const text = 'define ACTION Wave { R_UP_ARM 0 0 -40:40 { 0 0 N1 } }\n' +
    'define GROUP "Hands" of actions { Wave }\n' +
    'define SCRIPT "Greet" { { Wave } }\n';
  assert.deepEqual(errorsOf(await open(uri, text)), []);
  const rename = (newName) => connection.sendRequest('textDocument/rename', {
    textDocument: { uri }, position: positionOf(text, 'Wave {', { offset: 0 }), newName,
  });
  const bare = applyEdits(text, (await rename('Salute')).changes[uri]);
  assert.equal(bare.split('Salute').length - 1, 3, bare);
  assert.ok(!bare.includes('"Salute"'), bare);
  for (const reserved of ['wait', 'Repeat', 'N1', 't']) {
    const quoted = applyEdits(text, (await rename(reserved)).changes[uri]);
    assert.equal(quoted.split(`"${reserved}"`).length - 1, 3, quoted);
    assert.deepEqual(errorsOf(await change(uri, quoted, 2)), [], quoted);
    await change(uri, text, 3);
  }
  await connection.sendNotification('textDocument/didClose', { textDocument: { uri } });
});

test('hover says what a keyword means, an action\'s parts and a rule\'s factors', async () => {
  const text = textOf('joke.improv');
  const uri = uriOf('joke.improv');
  const hover = (position) => connection.sendRequest('textDocument/hover', { textDocument: { uri }, position });
  const keyword = await hover(positionOf(text, 'define PLACE'));
  assert.match(keyword.contents.value, /declaration/);
  const cue = await hover(positionOf(text, 'cue {'));
  assert.match(cue.contents.value, /tells other actors/);
  const rule = await hover(positionOf(text, '"feelings toward player"'));
  assert.match(rule.contents.value, /decision rule/);
  assert.match(rule.contents.value, /factors/);
  const action = await hover(positionOf(text, '"Laugh"'));
  assert.match(action.contents.value, /\*\*action\*\* "Laugh" — gestures\.improv/);
  assert.match(action.contents.value, /moves: SMILE, HEAD, CHEST/);
});

test('completion offers the names that fit, and keywords', async () => {
  const uri = uriOf('complete-me.improv');
  const text = textOf('joke.improv') + '\ndefine SCRIPT "More" { { choose from { "Laugh" } based on "';
  await open(uri, text);
  const lines = text.split('\n');
  const end = { line: lines.length - 1, character: lines[lines.length - 1].length };
  const rules = await connection.sendRequest('textDocument/completion', { textDocument: { uri }, position: end });
  const labels = rules.items.map((i) => i.label);
  assert.ok(labels.includes('feelings toward player'));
  assert.ok(!labels.includes('Izzy'));
  const anything = await connection.sendRequest('textDocument/completion', {
    textDocument: { uri }, position: { line: lines.length - 1, character: 0 },
  });
  const all = anything.items.map((i) => i.label);
  assert.ok(all.includes('define') && all.includes('Izzy') && all.includes('Stand'));
});

test('malformed frames and JSON get error responses, and the server goes on', async () => {
  const before = loggedErrors.length;
  server.stdin.write('Content-Length: 5\r\n\r\n{bad}');
  server.stdin.write('Content-Length: 3\r\n\r\n[1]');
  server.stdin.write('Content-Length: many\r\n\r\n');
  server.stdin.write('no header at all\r\n\r\n');
  // A huge declared length is refused, not allocated: its body is skipped.
  server.stdin.write(`Content-Length: ${17 << 20}\r\n\r\n`);
  server.stdin.write(Buffer.alloc(17 << 20, 0x20));
  const symbols = await connection.sendRequest('textDocument/documentSymbol', {
    textDocument: { uri: uriOf('joke.improv') },
  });
  assert.ok(symbols.length > 10);
  const logged = loggedErrors.slice(before).join('\n');
  assert.match(logged, /-32700/);
  assert.match(logged, /-32600/);
  assert.ok(loggedErrors.length - before >= 5, logged);
  await assert.rejects(connection.sendRequest('no/such/method', {}), (error) => error.code === -32601);
  await assert.rejects(connection.sendRequest('textDocument/hover', { textDocument: 3 }),
    (error) => error.code === -32602);
});

test('shutdown then exit ends the process', async () => {
  assert.equal(await connection.sendRequest('shutdown'), null);
  await connection.sendNotification('exit');
  assert.equal(await exited, 0);
});
