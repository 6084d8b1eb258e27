# src/experiments: filled in by its issue
