%YAML 1.2
---
