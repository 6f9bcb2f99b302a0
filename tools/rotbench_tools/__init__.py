"""rotbench's tools: everything that reads the JSON a `rotbench` run writes.

The commands (`rotbench-tools COMMAND`, __main__.py, docs/tools.md): the CI gate's judge and ledger
(compare, landings, merge_runs, gate_matrix), the reports and their index (report,
drivers_report, catalogue_report, reference, readme, index, fingerprint, sweep), the JIT code
analysis (codegen) and the device list (devices). The libraries they share: rotbench_json (the
JSON, validated), grouping (runs by device and driver), markdown and plots.
"""
