// The sign-in page: the account's name and password to the website, which signs in with the
// server and keeps the session in an HttpOnly cookie.
import { api, hideBanner } from '/common.js';

const form = document.getElementById('signin');
const error = document.getElementById('signin-error');
const next = new URLSearchParams(location.search).get('next');

// Already signed in: straight on.
api('me').then(() => { location.href = safeNext(); }).catch(() => {});

function safeNext() {
  return next && /^\/[a-z]+\.html$/.test(next) ? next : '/map.html';
}

form.addEventListener('submit', async ev => {
  ev.preventDefault();
  error.textContent = '';
  const button = document.getElementById('signin-button');
  button.disabled = true;
  try {
    await api('login', { method: 'POST', body: { user: form.user.value, password: form.password.value } });
    hideBanner();
    location.href = safeNext();
  } catch (e) {
    error.textContent = e.http === 503 ? 'The fleet\u2019s server does not answer; try again in a moment.'
                                       : 'Sign-in refused: ' + e.message;
    form.password.select();
  } finally {
    button.disabled = false;
  }
});
