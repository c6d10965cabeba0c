"""What goes in and out of files: the scenario schema and loader (``scenario``), the strict YAML
reader (``yaml_strict``), atomic outputs (``outputs``), interrupts (``interrupt``), the run
record (``record``), one scenario run to its outputs (``simulate``) and the reproduce report
(``report``)."""
