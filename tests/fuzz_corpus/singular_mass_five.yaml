# dot(x) and dot(y) enter only as dot(x) + dot(y): M is singular along dot(x) - dot(y), and no
# constraint determines it (5 coordinates: sympy's LU solve raised NonInvertibleMatrixError)
name: singular_mass_five
coordinates: [x, y, z, w, e]
kinetic: (dot(x) + dot(y))**2/2 + dot(z)**2/2 + dot(w)**2/2 + dot(e)**2/2 + dot(z)*dot(w)/4
