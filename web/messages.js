// The page's error and notice lines (#error, #notice).
import { el, clear, $ } from './dom.js';
import { T } from './text.js';

export function showError(msg) {
  const box = clear($('#error'));
  box.append(el('span', { text: msg }), el('button', { type: 'button', class: 'small', 'aria-label': T.dismissError, onclick: clearError }, T.dismiss));
}

export function clearError() { clear($('#error')); }

export function showNotice(msg) {
  const box = clear($('#notice'));
  if (msg) box.append(el('span', { text: msg }), el('button', { type: 'button', class: 'small', 'aria-label': T.dismissNotice, onclick: () => clear($('#notice')) }, T.ok));
}
