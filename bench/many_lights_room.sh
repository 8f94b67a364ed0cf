#!/bin/sh
# bench/many_lights_room.sh K > roomK.scene: an 8 x 3 x 8 m room with K x K lamps (0.3 m squares, 2 triangles each) spread over its ceiling.
k=$1
awk -v k=$k 'BEGIN {
  print "film 128 128"
  print "camera eye 0 1.5 3.9 target 0 1.0 0 up 0 1 0 fov 60"
  print "material white kd 0.7"
  print "material red kd 0.6 0.1 0.1"
  print "material lamp ke 20"
  print "quad -4 0 -4  -4 0 4  4 0 4  4 0 -4  white"
  print "quad -4 3 -4  4 3 -4  4 3 4  -4 3 4  white"
  print "quad -4 0 -4  4 0 -4  4 3 -4  -4 3 -4  white"
  print "quad -4 0 -4  -4 3 -4  -4 3 4  -4 0 4  red"
  print "quad 4 0 -4  4 0 4  4 3 4  4 3 -4  white"
  print "quad -4 0 4  -4 3 4  4 3 4  4 0 4  white"
  print "sphere 0 0.6 0 0.6 white"
  s = 0.15
  for (i = 0; i < k; i++) for (j = 0; j < k; j++) {
    x = -4 + 8 * (i + 0.5) / k; z = -4 + 8 * (j + 0.5) / k
    printf "quad %g 2.99 %g  %g 2.99 %g  %g 2.99 %g  %g 2.99 %g  lamp\n", x-s, z-s, x+s, z-s, x+s, z+s, x-s, z+s
  }
}'
