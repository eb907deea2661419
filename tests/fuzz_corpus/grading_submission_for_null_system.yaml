
student: s1004
name: Correct, in other forms
answers:
  # m written as the student's number 3; J = 1 by name
  mass_matrix: [[3, 0, 0], [0, 3, 0], [0, 0, J]]
  # on the constraint distribution dot(y) = dot(x)*tan(phi), so dot(x)**2 + dot(y)**2 = dot(x)**2/cos(phi)**2
  energy: "m*dot(x)**2/(2*cos(phi)**2) + J*dot(phi)**2/2 - m*g*sin(alpha)*x"
  # factored
  constraint_force: "-m*(g*sin(alpha)*sin(phi) + dot(phi)*(dot(x)*cos(phi) + dot(y)*sin(phi)))"
  # not the turning rate: the speed along the blade less its gravity part, conserved while dot(phi) != 0
  conserved: "dot(x)*cos(phi) + dot(y)*sin(phi) - g*sin(alpha)*sin(phi)/dot(phi)"
  # sin(alpha) as 2 sin(alpha/2) cos(alpha/2)
  speed_rate: "2*g*sin(alpha/2)*cos(alpha/2)*cos(phi)"
  # sin(w t)**2 written with the double angle
  closed_form:
    phi: omega*t
    x: g*sin(alpha)*(1 - cos(2*omega*t))/(4*omega**2)
    y: g*sin(alpha)*(2*omega*t - sin(2*omega*t))/(4*omega**2)
