// The Improv extension for VS Code: the grammar (package.json, contributes.grammars) highlights
// .improv files; this file starts the language server, `improv lsp` over standard input/output,
// with vscode-languageclient. The command is the setting improv.path (default `improv`).
//
// When the server cannot start (no improv command there, or an improv without `lsp`), the
// extension says so once and goes on with highlighting only; it never restarts a server that
// exits, so a missing one is not reported again and again.

'use strict';

const vscode = require('vscode');

let client;   // the running LanguageClient, or undefined
let output;   // the "Improv" output channel

function serverCommand() {
  return vscode.workspace.getConfiguration('improv').get('path', 'improv') || 'improv';
}

function reportNoServer(command, reason) {
  const text = `Improv: the language server \`${command} lsp\` could not start (${reason}). ` +
    'Highlighting still works; set improv.path to the improv command to get diagnostics.';
  output.appendLine(text);
  vscode.window.showWarningMessage(text);
}

async function startServer() {
  let languageclient;
  try {
    languageclient = require('vscode-languageclient/node');
  } catch (error) {
    reportNoServer(serverCommand(), 'vscode-languageclient is not installed: run `npm install` in the extension folder');
    return;
  }
  const { LanguageClient, TransportKind, ErrorAction, CloseAction } = languageclient;
  const command = serverCommand();
  const serverOptions = { command, args: ['lsp'], transport: TransportKind.stdio };
  const clientOptions = {
    documentSelector: [{ scheme: 'file', language: 'improv' }, { scheme: 'untitled', language: 'improv' }],
    outputChannel: output,
    // One failure is enough: report it (below) and stay down rather than restarting in a loop.
    initializationFailedHandler: () => false,
    errorHandler: {
      error: () => ({ action: ErrorAction.Shutdown, handled: true }),
      closed: () => ({ action: CloseAction.DoNotRestart, handled: true }),
    },
  };
  const candidate = new LanguageClient('improv', 'Improv language server', serverOptions, clientOptions);
  try {
    await candidate.start();
    client = candidate;
    output.appendLine(`Improv: started \`${command} lsp\`.`);
  } catch (error) {
    reportNoServer(command, error && error.message ? error.message : String(error));
    try { await candidate.stop(); } catch (_) { /* it never ran */ }
  }
}

async function stopServer() {
  const running = client;
  client = undefined;
  if (running) {
    try { await running.stop(); } catch (_) { /* already gone */ }
  }
}

async function activate(context) {
  output = vscode.window.createOutputChannel('Improv');
  context.subscriptions.push(output);
  context.subscriptions.push(vscode.workspace.onDidChangeConfiguration(async (event) => {
    if (!event.affectsConfiguration('improv.path')) return;
    await stopServer();
    await startServer();
  }));
  await startServer();
}

function deactivate() {
  return stopServer();
}

module.exports = { activate, deactivate };
