#set ground.layers.0.E=1 MPa
name: index a default list
