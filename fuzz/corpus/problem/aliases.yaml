name: &n x
chapter: 2
unknown: [*n, *n, {a: &m [1, 2]}, *m]
