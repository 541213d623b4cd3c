name: a
duration_s: 5
---
name: b
