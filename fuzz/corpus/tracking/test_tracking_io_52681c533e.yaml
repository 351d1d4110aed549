duration: 5
output_step: 0.1
reference: {kind: circle, size: 0.5, rate: -0.2}
controller: {outer: lookahead}
drive: {kind: torque}
