name: chain
parameters: {m: 1}
coordinates: [x, y1, y2, y3, y4, y5, y6, y7, y8, y9, y10, y11, y12, y13, y14, y15, y16]
kinetic: m/2*dot(x)**2
constraints:
  holonomic:
    - {name: c1, expr: y1 - (x + x*x + 1)*(x - 1), eliminate: y1}
    - {name: c2, expr: y2 - (y1 + x*y1 + 1)*(y1 - 1), eliminate: y2}
    - {name: c3, expr: y3 - (y2 + x*y2 + 1)*(y2 - 1), eliminate: y3}
    - {name: c4, expr: y4 - (y3 + x*y3 + 1)*(y3 - 1), eliminate: y4}
    - {name: c5, expr: y5 - (y4 + x*y4 + 1)*(y4 - 1), eliminate: y5}
    - {name: c6, expr: y6 - (y5 + x*y5 + 1)*(y5 - 1), eliminate: y6}
    - {name: c7, expr: y7 - (y6 + x*y6 + 1)*(y6 - 1), eliminate: y7}
    - {name: c8, expr: y8 - (y7 + x*y7 + 1)*(y7 - 1), eliminate: y8}
    - {name: c9, expr: y9 - (y8 + x*y8 + 1)*(y8 - 1), eliminate: y9}
    - {name: c10, expr: y10 - (y9 + x*y9 + 1)*(y9 - 1), eliminate: y10}
    - {name: c11, expr: y11 - (y10 + x*y10 + 1)*(y10 - 1), eliminate: y11}
    - {name: c12, expr: y12 - (y11 + x*y11 + 1)*(y11 - 1), eliminate: y12}
    - {name: c13, expr: y13 - (y12 + x*y12 + 1)*(y12 - 1), eliminate: y13}
    - {name: c14, expr: y14 - (y13 + x*y13 + 1)*(y13 - 1), eliminate: y14}
    - {name: c15, expr: y15 - (y14 + x*y14 + 1)*(y14 - 1), eliminate: y15}
    - {name: c16, expr: y16 - (y15 + x*y15 + 1)*(y15 - 1), eliminate: y16}
