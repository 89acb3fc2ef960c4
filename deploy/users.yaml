# The people cobot-server knows at start (cobot-server --users deploy/users.yaml, or `users:` in
# deploy/server.yaml). Format: server/store/users_file.h. Administrators may cancel anyone's task
# and book for anyone; users only their own. A user signs in (cobotctl login NAME) with the
# password of `password_file:` (relative to this file) or `password_hash:` (an argon2id string,
# `cobotctl hash-password` prints one); a user with neither cannot sign in until an administrator
# sets one (cobotctl users passwd NAME). A password here only seeds: one changed later is kept.
users:
  # The main job's account (deploy/run.sh: the scenario books as it, cobotctl reads as it).
  # deploy/demo.password is a DEMO SECRET, public in this repository: never use it for a
  # fleet on a shared network; give real users their own passwords.
  - name: Demo Operator
    email: operator@example.org
    role: administrator
    password_file: demo.password
  - name: Manuela Veloso
    email: manuela@example.org
    role: administrator
  - name: Joydeep Biswas
    email: joydeep@example.org
  - name: Brian Coltin
    email: brian@example.org
  - name: Stephanie Rosenthal
    email: stephanie@example.org
    role: user
