name: x
name: y
mass: {kg: "1.9"}
