output_dir: o
health:
  period_ms: fast
