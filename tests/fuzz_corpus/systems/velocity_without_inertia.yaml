# y has no inertia, but the constraint determines dot(y): regular (the unrolled LDL solve of the
# compiled problem divided by the structurally zero pivot and LLVM refused its infinity)
name: velocity_without_inertia
coordinates: [x, y]
kinetic: dot(x)**2/2
potential: x**2/2
constraints:
  nonholonomic:
    - {name: c, expr: dot(y) - dot(x)}
