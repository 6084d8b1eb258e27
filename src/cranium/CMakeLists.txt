# src/cranium: filled in by its issue
