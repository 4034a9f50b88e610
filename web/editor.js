// The editor of the scene's files (`improv serve --edit`, docs/PROTOCOL.md "Editing"), beside the
// stage on the director's page: CodeMirror 6, the language highlighted, the server's diagnostics
// of the text as typed underlined with their messages (it checks the text without applying
// it), completion of the scene's names and the language's keywords, and "Apply", which saves
// the file; the server's live reload does the rest.

import { EditorView, basicSetup } from 'codemirror';
import { EditorState } from '@codemirror/state';
import { StreamLanguage } from '@codemirror/language';
import { linter, lintGutter } from '@codemirror/lint';
import { autocompletion } from '@codemirror/autocomplete';

// The language's tokens, for highlighting: comments (`--` to the end of the line), quoted
// names, numbers, keywords (any case), braces.
function improvLanguage(keywords) {
  const words = new Set(keywords.map((k) => k.toLowerCase()));
  return StreamLanguage.define({
    token(stream) {
      if (stream.eatSpace()) return null;
      if (stream.match('--')) { stream.skipToEnd(); return 'comment'; }
      if (stream.peek() === '"') {
        stream.next();
        while (!stream.eol()) {
          const c = stream.next();
          if (c === '\\') stream.next(); else if (c === '"') break;
        }
        return 'string';
      }
      if (stream.match(/^-?(\d+\.?\d*|\.\d+)/)) return 'number';
      if (stream.match(/^[{}()]/)) return 'bracket';
      if (stream.match(/^[A-Za-z_][A-Za-z0-9_\-']*/)) {
        const word = stream.current().toLowerCase();
        if (/^n\d$/.test(word) || word === 't') return 'variableName.special';
        return words.has(word) ? 'keyword' : 'variableName';
      }
      stream.next();
      return 'operator';
    },
    languageData: { commentTokens: { line: '--' } },
  });
}

// The offset in `text` (a line) of byte column `column` (from 1) of its UTF-8.
function offsetOf(text, column) {
  const encoder = new TextEncoder();
  let bytes = 1;
  for (let i = 0; i < text.length; i++) {
    if (bytes >= column) return i;
    const code = text.codePointAt(i);
    bytes += encoder.encode(String.fromCodePoint(code)).length;
    if (code > 0xffff) i++;
  }
  return text.length;
}

// `request(message)` sends a request and resolves to its reply.
export function createEditor(container, request) {
  const tabs = document.createElement('div');
  tabs.className = 'editor-tabs';
  const apply = document.createElement('button');
  apply.textContent = 'Apply';
  apply.title = 'Save the file; the stage reloads it as it runs';
  const state = document.createElement('span');
  state.className = 'hint';
  const bar = document.createElement('div');
  bar.className = 'editor-bar';
  bar.append(tabs, apply, state);
  const host = document.createElement('div');
  host.className = 'editor-host';
  container.append(bar, host);

  let files = [], current = null, view = null, names = [], keywords = [];
  const saved = new Map();  // path -> the text as saved

  async function check(v) {
    const text = v.state.doc.toString();
    const reply = await request({ type: 'check', path: current, text });
    if (reply.type !== 'check' || v.state.doc.toString() !== text) return [];
    names = reply.names;
    const out = [];
    for (const d of reply.diagnostics) {
      if (d.path !== current || d.severity === 'note') continue;
      const line = v.state.doc.line(Math.min(Math.max(d.line, 1), v.state.doc.lines));
      const from = line.from + offsetOf(line.text, d.column);
      const to = Math.max(from + 1, line.from + offsetOf(line.text, d.end));
      out.push({ from, to: Math.min(to, line.to), severity: d.severity, message: d.message });
    }
    return out;
  }

  function complete(context) {
    const word = context.matchBefore(/"?[^"\s{}()]*$/);
    if (!word || (word.from === word.to && !context.explicit)) return null;
    const quoted = word.text.startsWith('"');
    const options = names.map((n) => ({ label: `"${n.name}"`, detail: n.kind, type: 'variable' }));
    if (!quoted) for (const k of keywords) options.push({ label: k, type: 'keyword' });
    return { from: word.from, options, validFor: /^"?[^"\s{}()]*$/ };
  }

  function open(path) {
    const file = files.find((f) => f.path === path);
    if (!file) return;
    if (view && current) files.find((f) => f.path === current).text = view.state.doc.toString();
    current = path;
    const extensions = [basicSetup, improvLanguage(keywords), lintGutter(),
                        linter(check, { delay: 400 }), autocompletion({ override: [complete] }),
                        EditorView.updateListener.of((u) => { if (u.docChanged) showState(); })];
    const doc = EditorState.create({ doc: file.text, extensions });
    if (view) view.setState(doc); else view = new EditorView({ state: doc, parent: host });
    for (const tab of tabs.children) tab.classList.toggle('open', tab.dataset.path === path);
    showState();
  }

  function showState() {
    const dirty = view && view.state.doc.toString() !== saved.get(current);
    state.textContent = dirty ? 'edited — not applied' : 'as saved';
    apply.disabled = !dirty;
  }

  apply.onclick = async () => {
    const text = view.state.doc.toString();
    const reply = await request({ type: 'apply', path: current, text });
    if (reply.type === 'applied') {
      saved.set(current, text);
      state.textContent = 'saved — reloading';
    } else {
      state.textContent = reply.message ?? 'not saved';
    }
    apply.disabled = reply.type === 'applied';
  };

  // The scene's files as the server has them (again after a reload, unless edited here).
  async function load() {
    const dirty = view && current && view.state.doc.toString() !== saved.get(current);
    if (dirty) return;
    const reply = await request({ type: 'files' });
    if (reply.type !== 'files') return;
    files = reply.files;
    keywords = reply.keywords;
    saved.clear();
    for (const f of files) saved.set(f.path, f.text);
    tabs.textContent = '';
    for (const f of files) {
      const tab = document.createElement('button');
      tab.textContent = f.path;
      tab.dataset.path = f.path;
      tab.onclick = () => open(f.path);
      tabs.append(tab);
    }
    open(files.some((f) => f.path === current) ? current : files[0]?.path);
  }

  return { load, view: () => view };
}
