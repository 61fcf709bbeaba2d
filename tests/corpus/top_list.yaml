# expect: reject
- name: t
- duration: 1
