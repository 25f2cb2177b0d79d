hidden: 8
---
hidden: 9
