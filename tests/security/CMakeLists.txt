# DDS-Security: label "security" (docs/security.md). The PKI of each test process is made by
# scripts/security-init.sh (openssl) in the build tree; nothing generated is committed.
tadds_add_test(NAME test_security_files SOURCES test_security_files.cpp LIBS tadds_dds LABELS security)
add_dependencies(test_security_files tadds)
# Secured `tadds run`s with intruders (every role a process, loopback only): one at a time, and not
# beside the other `tadds run` tests (the same lock).
tadds_add_test(NAME test_security_e2e SOURCES test_security_e2e.cpp LIBS tadds_core LABELS security
               PROPERTIES RESOURCE_LOCK tadds_e2e_processes)
add_dependencies(test_security_e2e tadds)
# A raw capture of lo (root only; skipped otherwise).
tadds_add_test(NAME test_security_wire SOURCES test_security_wire.cpp LIBS tadds_core nlohmann_json::nlohmann_json
               LABELS security)
add_dependencies(test_security_wire tadds)
