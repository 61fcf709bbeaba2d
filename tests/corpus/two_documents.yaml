# expect: reject
name: t
---
name: u
