title: t
system:
