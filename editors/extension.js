// Starts `rhino lsp` for .rpl programs and world files. The language
// server does the work; this only tells VS Code how to run it.
const vscode = require('vscode');
const { LanguageClient } = require('vscode-languageclient/node');

let client;

exports.activate = function activate() {
  const command = vscode.workspace.getConfiguration('rhino').get('path') || 'rhino';
  client = new LanguageClient(
    'rhino',
    'rhino',
    { command, args: ['lsp'] },
    {
      documentSelector: [
        { scheme: 'file', language: 'rpl' },
        { scheme: 'file', pattern: '**/*.world.toml' },
      ],
    },
  );
  return client.start();
};

exports.deactivate = function deactivate() {
  return client ? client.stop() : undefined;
};
