# Accounts: passwords, PINs and tokens (libsodium; its own small library, which cobotctl uses
# for hash-password), sign-in, user administration, the dialog's cancel policy, the audit log,
# and the gate every client request passes before the booking core.
cobot_library(cobot_secrets SRCS secrets.cc DEPS cobot_common PRIVATE_DEPS PkgConfig::SODIUM)
cobot_library(cobot_accounts
  SRCS account_service.cc request_gate.cc
  DEPS cobot_booking cobot_store cobot_secrets)
