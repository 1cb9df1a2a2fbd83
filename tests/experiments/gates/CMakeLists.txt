# gates_test: the gates machinery (files, errors, table, exit codes) on a constructed short run.
armtwin_add_test(NAME gates_test
  SOURCES gates_test.cpp
  LIBS armtwin::experiments_cli
  LABELS experiments)
# project_gates_test: the project's own regression gates for the paper's claims
# (experiments/gates/paper.toml), and a degraded parameter set that must fail them.
armtwin_add_test(NAME project_gates_test
  SOURCES project_gates_test.cpp
  LIBS armtwin::experiments_gates
  LABELS gates)
# gate_reports_test: what `armtwin gates` writes besides its table: --junit, --json, --baseline.
armtwin_add_test(NAME gate_reports_test
  SOURCES gate_reports_test.cpp
  LIBS armtwin::experiments_cli
  LABELS experiments)
