// The editor grammars (editors/): the TextMate grammar, run by vscode-textmate with the
// vscode-oniguruma regular expressions (both devDependencies of web/, as VS Code itself runs
// them), tokenizes every bundled example and every paper example (examples/ and tests/, every
// .improv file) and scopes each token the way the language's own lexer (src/lang/lexer.cpp,
// mirrored below) reads it: comments as comments, quoted names as strings, numbers as numbers,
// keywords as keywords, and nothing as invalid.illegal nor left without a scope. Hand-written
// lines are checked token by token, an unterminated name among them. The Vim syntax file is
// checked for well-formedness (and, when vim is installed, for what it highlights), and the VS
// Code extension's package.json for files that exist.
//
// Environment: IMPROV_SOURCE_DIR (the repository: editors/, examples/, tests/, src/lang/lexer.cpp
// and web/node_modules); without it, the repository this file is in.

import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync, existsSync, mkdtempSync, mkdirSync, copyFileSync, writeFileSync, rmSync } from 'node:fs';
import { join, relative, dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { createRequire } from 'node:module';
import { spawnSync } from 'node:child_process';
import { tmpdir } from 'node:os';

const source = process.env.IMPROV_SOURCE_DIR || resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
const require = createRequire(join(source, 'web', 'package.json'));
const vsctm = require('vscode-textmate');
const oniguruma = require('vscode-oniguruma');

const grammarPath = join(source, 'editors', 'improv.tmLanguage.json');
const vimPath = join(source, 'editors', 'improv.vim');
const vscodeDir = join(source, 'editors', 'vscode');

// The keywords, from the lexer itself: {"define", Keyword::define}, ...
const keywords = new Set(
  [...readFileSync(join(source, 'src', 'lang', 'lexer.cpp'), 'utf8').matchAll(/\{"([^"]+)", Keyword::\w+\}/g)]
    .map((m) => m[1]));

// ---- A mirror of src/lang/lexer.cpp, one line at a time (no token spans lines) -----------------

const isAlpha = (c) => c !== undefined && /[A-Za-z_]/.test(c);
const isDigit = (c) => c !== undefined && /[0-9]/.test(c);
const isWordChar = (c) => isAlpha(c) || isDigit(c);
const isQuote = (c) => c === '"' || c === '“' || c === '”';
const isSpace = (c) => ' \t\r\f\v'.includes(c);
const classify = (word) => (keywords.has(word.toLowerCase().replace('’', "'")) ? word.toLowerCase().replace('’', "'") : null);

function lexLine(line) {
  const tokens = [];
  let i = 0;
  const push = (kind, start, end, extra = {}) => tokens.push({ kind, start, end, text: line.slice(start, end), ...extra });
  while (i < line.length) {
    const c = line[i];
    if (isSpace(c)) { ++i; continue; }
    if (c === '-' && line[i + 1] === '-') { push('comment', i, line.length); break; }
    if ('{}():,+-*/'.includes(c)) { push('punctuation', i, i + 1); ++i; continue; }
    if (isQuote(c)) {
      let j = i + 1, closed = false;
      while (j < line.length) {
        if (line[j] === '\\' && (line[j + 1] === '"' || line[j + 1] === '\\')) { j += 2; continue; }
        if (isQuote(line[j])) { ++j; closed = true; break; }
        ++j;
      }
      push('string', i, j, { unterminated: !closed });
      i = j;
      continue;
    }
    if (isDigit(c) || (c === '.' && isDigit(line[i + 1]))) {
      let j = i;
      while (isDigit(line[j])) ++j;
      if (line[j] === '.') { ++j; while (isDigit(line[j])) ++j; }
      let malformed = false;
      while (isWordChar(line[j]) || line[j] === '.') { ++j; malformed = true; }
      push('number', i, j, { malformed });
      i = j;
      continue;
    }
    if (isAlpha(c)) {
      let j = i;
      const run = () => { while (isWordChar(line[j])) ++j; };
      run();
      if (line[j] === "'" && isAlpha(line[j + 1])) {
        ++j; run();
      } else if (line[j] === '’' && isAlpha(line[j + 1])) {
        ++j; run();
        push('word', i, j, { keyword: classify(line.slice(i, j)) });
        i = j;
        continue;
      }
      if (line[j] === '.' && isAlpha(line[j + 1])) { ++j; run(); }
      if (line[j] === '/' && classify(line.slice(i, j)) === 'his') {
        let k = j + 1;
        while (isWordChar(line[k])) ++k;
        if (classify(line.slice(j + 1, k)) === 'her') j = k;
      }
      push('word', i, j, { keyword: classify(line.slice(i, j)) });
      i = j;
      continue;
    }
    push('bad', i, i + 1);  // the lexer reports a run of them as one error; here, one a character
    ++i;
  }
  return tokens;
}

// ---- The grammar ------------------------------------------------------------------------------

let grammar;

before(async () => {
  const wasm = readFileSync(join(source, 'web', 'node_modules', 'vscode-oniguruma', 'release', 'onig.wasm'));
  await oniguruma.loadWASM(wasm.buffer.slice(wasm.byteOffset, wasm.byteOffset + wasm.byteLength));
  const registry = new vsctm.Registry({
    onigLib: Promise.resolve({
      createOnigScanner: (patterns) => new oniguruma.OnigScanner(patterns),
      createOnigString: (text) => new oniguruma.OnigString(text),
    }),
    loadGrammar: async (scopeName) =>
      scopeName === 'source.improv' ? vsctm.parseRawGrammar(readFileSync(grammarPath, 'utf8'), grammarPath) : null,
  });
  grammar = await registry.loadGrammar('source.improv');
  assert.ok(grammar, 'the grammar loads');
});

// Tokenizes lines in order, carrying the rule stack; for each line its tokens and, for each
// character, the scopes of the token holding it.
function tokenize(lines) {
  let stack = vsctm.INITIAL;
  return lines.map((line) => {
    const result = grammar.tokenizeLine(line, stack);
    stack = result.ruleStack;
    const tokens = result.tokens.map((t) => ({
      text: line.slice(t.startIndex, Math.min(t.endIndex, line.length)), scopes: t.scopes,
    }));
    const at = new Array(line.length);
    for (const t of result.tokens) {
      for (let k = t.startIndex; k < Math.min(t.endIndex, line.length); ++k) at[k] = t.scopes;
    }
    return { tokens, at };
  });
}

const has = (scopes, prefix) => scopes.some((s) => s === prefix || s.startsWith(prefix + '.'));
const KEYWORDISH = ['keyword', 'storage.type', 'variable.language', 'constant.language'];

// Every way the grammar's reading of `lines` differs from the lexer's; `valid` files may also
// have no invalid.illegal token and no character left with the root scope alone.
function disagreements(name, lines, { valid }) {
  const problems = [];
  const scoped = tokenize(lines);
  lines.forEach((line, n) => {
    const where = (col) => `${name}:${n + 1}:${col + 1}`;
    const { tokens, at } = scoped[n];
    if (valid) {
      for (const t of tokens) {
        if (has(t.scopes, 'invalid.illegal')) problems.push(`${where(line.indexOf(t.text))}: '${t.text}' is ${t.scopes.at(-1)}`);
      }
      for (let k = 0; k < line.length; ++k) {
        if (!isSpace(line[k]) && at[k].length < 2) problems.push(`${where(k)}: '${line[k]}' has no scope`);
      }
    }
    for (const token of lexLine(line)) {
      const scopesOf = at.slice(token.start, token.end);
      const all = (prefix) => scopesOf.every((s) => has(s, prefix));
      const any = (prefixes) => scopesOf.every((s) => prefixes.some((p) => has(s, p)));
      const say = (what) => problems.push(`${where(token.start)}: ${token.kind} '${token.text}' is not ${what} (${[...new Set(scopesOf.map((s) => s.at(-1)))].join(', ')})`);
      if (valid && (token.kind === 'bad' || token.malformed || token.unterminated)) {
        problems.push(`${where(token.start)}: the lexer rejects '${token.text}'`);
      }
      switch (token.kind) {
        case 'comment':
          if (!all('comment.line.double-dash.improv')) say('a comment');
          break;
        case 'string':
          if (token.unterminated ? !all('invalid.illegal') : !all('string.quoted.double.improv')) {
            say(token.unterminated ? 'invalid.illegal (unterminated)' : 'a string');
          }
          break;
        case 'number':
          if (token.malformed ? !all('invalid.illegal') : !all('constant.numeric.improv')) {
            say(token.malformed ? 'invalid.illegal (malformed)' : 'a number');
          }
          break;
        case 'word':
          if (token.keyword === 'define' || token.keyword === 'include') {
            if (!all('keyword.other.declaration.improv')) say('keyword.other.declaration');
          } else if (token.keyword) {
            if (!any(KEYWORDISH)) say('a keyword');
          } else if (scopesOf.some((s) => has(s, 'keyword') || has(s, 'storage') || has(s, 'invalid'))) {
            say('a name');
          }
          break;
        case 'punctuation':
          if ('{}'.includes(token.text) && !all('punctuation.section.block')) say('a block brace');
          if (scopesOf.some((s) => s.length < 2 || has(s, 'invalid'))) say('scoped');
          break;
        case 'bad':
          if (!all('invalid.illegal')) say('invalid.illegal');
          break;
      }
    }
  });
  return problems;
}

function improvFiles(dir) {
  const found = [];
  for (const entry of readdirSync(dir, { withFileTypes: true })) {
    if (entry.name === 'node_modules' || entry.name.startsWith('.')) continue;
    const path = join(dir, entry.name);
    if (entry.isDirectory()) found.push(...improvFiles(path));
    else if (entry.name.endsWith('.improv')) found.push(path);
  }
  return found.sort();
}

test('the grammar scopes every bundled example and every paper example as the lexer reads it', () => {
  const files = [...improvFiles(join(source, 'examples')), ...improvFiles(join(source, 'tests'))];
  assert.ok(files.some((f) => f.includes(join('tests', 'lang', 'paper'))), 'the paper examples (tests/lang/paper) are among them');
  assert.ok(files.length >= 40, `every .improv file: ${files.length}`);
  const problems = [];
  for (const file of files) {
    const lines = readFileSync(file, 'utf8').split(/\r?\n/);
    problems.push(...disagreements(relative(source, file), lines, { valid: true }));
  }
  assert.deepEqual(problems, []);
});

test('every keyword of the lexer, in any letter case, is scoped as a keyword', () => {
  assert.ok(keywords.size > 100 && keywords.has('define') && keywords.has("doesn't"), 'the lexer\'s keywords were read');
  const lines = [...keywords].flatMap((k) => [k, k.toUpperCase(), `x ${k} x`]);
  assert.deepEqual(disagreements('keywords', lines, { valid: true }), []);
  for (const k of keywords) {
    const [{ tokens }] = tokenize([k]);
    assert.equal(tokens.length, 1, `'${k}' is one token: ${JSON.stringify(tokens)}`);
  }
});

// The tokens of one line (or of the last of several) as [text, most specific scope], spaces left out.
function scopesOf(...lines) {
  const scoped = tokenize(lines);
  return scoped.at(-1).tokens.filter((t) => t.text.trim() !== '').map((t) => [t.text, t.scopes.at(-1)]);
}

test('an action line, token by token', () => {
  assert.deepEqual(scopesOf('define ACTION "Wave_left" { L_UP_ARM 0 0 -40:40 { 0 0 N1 } }'), [
    ['define', 'keyword.other.declaration.improv'],
    ['ACTION', 'storage.type.improv'],
    ['"', 'punctuation.definition.string.begin.improv'],
    ['Wave_left', 'string.quoted.double.improv'],
    ['"', 'punctuation.definition.string.end.improv'],
    ['{', 'punctuation.section.block.begin.improv'],
    ['L_UP_ARM', 'support.constant.part.improv'],
    ['0', 'constant.numeric.improv'],
    ['0', 'constant.numeric.improv'],
    ['-', 'keyword.operator.arithmetic.improv'],
    ['40', 'constant.numeric.improv'],
    [':', 'keyword.operator.range.improv'],
    ['40', 'constant.numeric.improv'],
    ['{', 'punctuation.section.block.begin.improv'],
    ['0', 'constant.numeric.improv'],
    ['0', 'constant.numeric.improv'],
    ['N1', 'support.function.noise.improv'],
    ['}', 'punctuation.section.block.end.improv'],
    ['}', 'punctuation.section.block.end.improv'],
  ]);
  assert.deepEqual(scopesOf('  PELVIS.y 0:.25 { .5 + .5 * sin(2 * pi * t) }  -- a hop'), [
    ['PELVIS', 'support.constant.part.improv'],
    ['.', 'punctuation.accessor.improv'],
    ['y', 'support.constant.dof.improv'],
    ['0', 'constant.numeric.improv'],
    [':', 'keyword.operator.range.improv'],
    ['.25', 'constant.numeric.improv'],
    ['{', 'punctuation.section.block.begin.improv'],
    ['.5', 'constant.numeric.improv'],
    ['+', 'keyword.operator.arithmetic.improv'],
    ['.5', 'constant.numeric.improv'],
    ['*', 'keyword.operator.arithmetic.improv'],
    ['sin', 'support.function.builtin.improv'],
    ['(', 'punctuation.section.parens.begin.improv'],
    ['2', 'constant.numeric.improv'],
    ['*', 'keyword.operator.arithmetic.improv'],
    ['pi', 'constant.language.pi.improv'],
    ['*', 'keyword.operator.arithmetic.improv'],
    ['t', 'variable.language.time.improv'],
    [')', 'punctuation.section.parens.end.improv'],
    ['}', 'punctuation.section.block.end.improv'],
    ['--', 'punctuation.definition.comment.improv'],
    [' a hop', 'comment.line.double-dash.improv'],
  ]);
});

test('scripts, rules and the paper\'s spellings, token by token', () => {
  assert.deepEqual(scopesOf('define DECISION-RULE: "how courageous" { factor { my "Courage" equals its "Courage Level" to within .5 } }')
    .filter(([text]) => text !== '"'), [
    ['define', 'keyword.other.declaration.improv'],
    ['DECISION-RULE', 'storage.type.improv'],
    [':', 'punctuation.separator.colon.improv'],
    ['how courageous', 'string.quoted.double.improv'],
    ['{', 'punctuation.section.block.begin.improv'],
    ['factor', 'keyword.other.improv'],
    ['{', 'punctuation.section.block.begin.improv'],
    ['my', 'variable.language.improv'],
    ['Courage', 'string.quoted.double.improv'],
    ['equals', 'keyword.operator.comparison.improv'],
    ['its', 'variable.language.improv'],
    ['Courage Level', 'string.quoted.double.improv'],
    ['to', 'keyword.other.improv'],
    ['within', 'keyword.operator.comparison.improv'],
    ['.5', 'constant.numeric.improv'],
    ['}', 'punctuation.section.block.end.improv'],
    ['}', 'punctuation.section.block.end.improv'],
  ]);
  assert.deepEqual(scopesOf('{ wait until { his/her "mood" doesn\'t equal 2 and not Wave_left is done } } { repeat }'), [
    ['{', 'punctuation.section.block.begin.improv'],
    ['wait', 'keyword.control.improv'],
    ['until', 'keyword.control.improv'],
    ['{', 'punctuation.section.block.begin.improv'],
    ['his/her', 'variable.language.improv'],
    ['"', 'punctuation.definition.string.begin.improv'],
    ['mood', 'string.quoted.double.improv'],
    ['"', 'punctuation.definition.string.end.improv'],
    ["doesn't", 'keyword.operator.comparison.improv'],
    ['equal', 'keyword.operator.comparison.improv'],
    ['2', 'constant.numeric.improv'],
    ['and', 'keyword.operator.logical.improv'],
    ['not', 'keyword.operator.logical.improv'],
    ['Wave_left', 'variable.other.improv'],
    ['is', 'keyword.operator.comparison.improv'],
    ['done', 'constant.language.improv'],
    ['}', 'punctuation.section.block.end.improv'],
    ['}', 'punctuation.section.block.end.improv'],
    ['{', 'punctuation.section.block.begin.improv'],
    ['repeat', 'keyword.control.improv'],
    ['}', 'punctuation.section.block.end.improv'],
  ]);
  assert.deepEqual(scopesOf('include "gestures.improv"  do “Talk Gesture1” for 2 seconds'), [
    ['include', 'keyword.other.declaration.improv'],
    ['"', 'punctuation.definition.string.begin.improv'],
    ['gestures.improv', 'string.quoted.double.improv'],
    ['"', 'punctuation.definition.string.end.improv'],
    ['do', 'keyword.control.improv'],
    ['“', 'punctuation.definition.string.begin.improv'],
    ['Talk Gesture1', 'string.quoted.double.improv'],
    ['”', 'punctuation.definition.string.end.improv'],
    ['for', 'keyword.other.improv'],
    ['2', 'constant.numeric.improv'],
    ['seconds', 'keyword.other.unit.improv'],
  ]);
});

test('quotes, escapes and comments: -- inside a name is no comment, a quote inside a comment no name', () => {
  assert.deepEqual(scopesOf('say "a \\"b\\" \\\\ -- c" -- "d'), [
    ['say', 'keyword.control.improv'],
    ['"', 'punctuation.definition.string.begin.improv'],
    ['a ', 'string.quoted.double.improv'],
    ['\\"', 'constant.character.escape.improv'],
    ['b', 'string.quoted.double.improv'],
    ['\\"', 'constant.character.escape.improv'],
    ['\\\\', 'constant.character.escape.improv'],  // (the space before it is left out, as all spaces are)
    [' -- c', 'string.quoted.double.improv'],
    ['"', 'punctuation.definition.string.end.improv'],
    ['--', 'punctuation.definition.comment.improv'],
    [' "d', 'comment.line.double-dash.improv'],
  ]);
});

test('an unterminated name is invalid.illegal to the line\'s end, and the next line is back to normal', () => {
  const lines = ['say "Hello there { wait 2 seconds }', '{ wait 2 seconds } -- fine', 'say "a \\"', 'say "b"'];
  const [first, second, third, fourth] = tokenize(lines);
  assert.deepEqual(first.tokens.filter((t) => t.text.trim()).map((t) => [t.text, t.scopes.at(-1)]), [
    ['say', 'keyword.control.improv'],
    ['"', 'invalid.illegal.unterminated-string.improv'],
    ['Hello there { wait 2 seconds }', 'invalid.illegal.unterminated-string.improv'],
  ]);
  assert.deepEqual(second.tokens.filter((t) => t.text.trim()).map((t) => [t.text, t.scopes.at(-1)]), [
    ['{', 'punctuation.section.block.begin.improv'],
    ['wait', 'keyword.control.improv'],
    ['2', 'constant.numeric.improv'],
    ['seconds', 'keyword.other.unit.improv'],
    ['}', 'punctuation.section.block.end.improv'],
    ['--', 'punctuation.definition.comment.improv'],
    [' fine', 'comment.line.double-dash.improv'],
  ]);
  assert.ok(third.tokens.filter((t) => t.text.trim() && t.text !== 'say').every((t) => has(t.scopes, 'invalid.illegal')),
    'an escaped quote does not close a name');
  assert.ok(fourth.tokens.every((t) => !has(t.scopes, 'invalid')), 'and the line after it is normal');
  // The lexer's reading agrees, character by character.
  assert.deepEqual(disagreements('unterminated', lines, { valid: false }), []);
});

test('what the lexer rejects is invalid.illegal: malformed numbers and stray characters', () => {
  assert.deepEqual(scopesOf('wait 1e-3 2seconds 1.2.3 . @ é { 5--3 }'), [
    ['wait', 'keyword.control.improv'],
    ['1e', 'invalid.illegal.malformed-number.improv'],
    ['-', 'keyword.operator.arithmetic.improv'],
    ['3', 'constant.numeric.improv'],
    ['2seconds', 'invalid.illegal.malformed-number.improv'],
    ['1.2.3', 'invalid.illegal.malformed-number.improv'],
    ['.', 'invalid.illegal.character.improv'],
    ['@', 'invalid.illegal.character.improv'],
    ['é', 'invalid.illegal.character.improv'],
    ['{', 'punctuation.section.block.begin.improv'],
    ['5', 'constant.numeric.improv'],
    ['--', 'punctuation.definition.comment.improv'],
    ['3 }', 'comment.line.double-dash.improv'],
  ]);
  assert.deepEqual(disagreements('rejected', ['wait 1e-3 2seconds 1.2.3 . @ é { 5--3 }', "x' y ’z"], { valid: false }), []);
});

// ---- The Vim syntax file ------------------------------------------------------------------------

test('the Vim syntax file links every group it defines and covers every keyword', () => {
  const text = readFileSync(vimPath, 'utf8');
  const lines = text.split('\n');
  const defined = new Set(), linked = new Map(), keywordWords = new Set();
  for (const line of lines) {
    let m;
    if ((m = line.match(/^syn(?:tax)?\s+(keyword|match|region)\s+(\w+)\s+(.*)$/))) {
      defined.add(m[2]);
      if (m[1] === 'keyword') for (const w of m[3].split(/\s+/)) if (w && !w.includes('=')) keywordWords.add(w.toLowerCase());
    } else if ((m = line.match(/^hi(?:ghlight)?\s+def(?:ault)?\s+link\s+(\w+)\s+(\w+)\s*$/))) {
      linked.set(m[1], m[2]);
    }
  }
  assert.ok(defined.size >= 10, `syntax groups: ${[...defined]}`);
  for (const group of defined) assert.ok(linked.has(group), `${group} is linked with hi def link`);
  for (const group of linked.keys()) assert.ok(defined.has(group), `hi def link ${group} names a group that exists`);
  for (const group of defined) assert.match(group, /^improv[A-Z]\w*$/, 'groups are named improv…');
  assert.match(text, /let b:current_syntax = 'improv'/);
  assert.match(text, /autocmd BufRead,BufNewFile \*\.improv setfiletype improv/, 'it says how *.improv is detected');
  // Every keyword is a `syn keyword` word or, for the ones Vim cannot hold as keywords, a match.
  const byMatch = { "doesn't": /doesn\['’\]t/, his: /\\<his\\>\\%\(\/her/, 'his/her': /\\<his\\>\\%\(\/her/, decision: /\\<decision\\>/ };
  for (const k of keywords) {
    if (byMatch[k]) assert.match(text, byMatch[k], `${k} is matched`);
    else assert.ok(keywordWords.has(k), `${k} is a syn keyword`);
  }
});

const vim = ['/usr/bin/vim', '/usr/local/bin/vim'].find(existsSync);

test('Vim highlights a scene with the file\'s groups', { skip: vim ? false : 'vim is not installed' }, () => {
  const dir = mkdtempSync(join(tmpdir(), 'improv-vim-'));
  try {
    mkdirSync(join(dir, 'syntax'));
    copyFileSync(vimPath, join(dir, 'syntax', 'improv.vim'));
    const scene = join(dir, 'scene.improv');
    const cells = [  // [line, column (1-based), the group expected there]
      ['define ACTION "Wave_left" { R_HAND.x -.1:.2 { N0 } } -- a wave', [[1, 'improvDeclaration'], [8, 'improvStorage'],
        [16, 'improvString'], [29, 'improvPart'], [35, 'improvDof'], [38, 'improvOperator'], [39, 'improvNumber'],
        [47, 'improvNoise'], [54, 'improvComment']]],
      ['{ wait until { his/her "mood" doesn\'t equal 2 } } { repeat }', [[3, 'improvControl'], [16, 'improvLanguageVar'],
        [20, 'improvLanguageVar'], [31, 'improvComparison'], [36, 'improvComparison'], [39, 'improvComparison'], [58, 'improvControl']]],
      ['say "unterminated -- no comment', [[5, 'improvUnterminated'], [20, 'improvUnterminated']]],
      ['say "a \\" b" 1e-3 DECISION-RULE', [[5, 'improvString'], [9, 'improvEscape'], [14, 'improvError'], [19, 'improvStorage'], [27, 'improvStorage']]],
    ];
    writeFileSync(scene, cells.map(([line]) => line).join('\n') + '\n');
    const out = join(dir, 'out.txt');
    const probes = cells.flatMap(([, at], i) => at.map(([col]) => `synIDattr(synID(${i + 1}, ${col}, 1), 'name')`));
    const result = spawnSync(vim, ['-N', '-u', 'NONE', '-i', 'NONE', '-n', '-es',
      '--cmd', `set rtp^=${dir}`, '-c', 'syntax on', '-c', 'set filetype=improv',
      '-c', `call writefile([v:errmsg] + [${probes.join(', ')}], '${out}')`, '-c', 'qa!', scene], { timeout: 20000 });
    assert.equal(result.error, undefined);
    const [errmsg, ...groups] = readFileSync(out, 'utf8').split('\n');
    assert.equal(errmsg, '', 'sourcing the syntax file gave no error');
    const expected = cells.flatMap(([, at]) => at.map(([, group]) => group));
    assert.deepEqual(groups.slice(0, expected.length), expected);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

// ---- The VS Code extension -----------------------------------------------------------------------

test('the VS Code extension\'s package.json contributes the language, its grammar and the server setting', () => {
  const pkg = JSON.parse(readFileSync(join(vscodeDir, 'package.json'), 'utf8'));
  assert.equal(pkg.name, 'improv');
  assert.ok(pkg.engines?.vscode, 'engines.vscode');
  assert.ok(pkg.dependencies?.['vscode-languageclient'], 'vscode-languageclient is a dependency');
  assert.ok(existsSync(join(vscodeDir, pkg.main)), `main ${pkg.main} exists`);
  assert.ok(existsSync(join(vscodeDir, 'README.md')));
  const [language] = pkg.contributes.languages;
  assert.equal(language.id, 'improv');
  assert.deepEqual(language.extensions, ['.improv']);
  const config = JSON.parse(readFileSync(join(vscodeDir, language.configuration), 'utf8'));
  assert.equal(config.comments.lineComment, '--');
  assert.deepEqual(config.brackets, [['{', '}'], ['(', ')']]);
  const [contributed] = pkg.contributes.grammars;
  assert.equal(contributed.language, 'improv');
  assert.equal(contributed.scopeName, JSON.parse(readFileSync(grammarPath, 'utf8')).scopeName);
  // The grammar is copied into the extension by `npm run grammar` (prepare, vscode:prepublish),
  // from the one file that is committed; once copied, the copy is that file.
  assert.equal(contributed.path, './syntaxes/improv.tmLanguage.json');
  assert.match(pkg.scripts.grammar, /copyFileSync\('\.\.\/improv\.tmLanguage\.json', 'syntaxes\/improv\.tmLanguage\.json'\)/);
  assert.match(pkg.scripts.prepare, /npm run grammar/);
  assert.match(pkg.scripts['vscode:prepublish'], /npm run grammar/);
  const copy = join(vscodeDir, contributed.path);
  if (existsSync(copy)) assert.equal(readFileSync(copy, 'utf8'), readFileSync(grammarPath, 'utf8'), 'the copied grammar is current');
  assert.equal(pkg.contributes.configuration.properties['improv.path'].default, 'improv');
  const extension = readFileSync(join(vscodeDir, pkg.main), 'utf8');
  assert.match(extension, /args: \['lsp'\]/, 'it starts `improv lsp`');
  assert.match(extension, /get\('path', 'improv'\)/, 'from the setting improv.path');
  assert.equal(spawnSync(process.execPath, ['--check', join(vscodeDir, pkg.main)]).status, 0, 'extension.js parses');
});
