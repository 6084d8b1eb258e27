# src/robots: filled in by its issue
