# The people cobot-server knows at start (cobot-server --users deploy/users.yaml, or `users:` in
# deploy/server.yaml). Format: server/store/users_file.h. Administrators may cancel anyone's task;
# users only their own. People who book under another name are remembered as users too.
users:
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
