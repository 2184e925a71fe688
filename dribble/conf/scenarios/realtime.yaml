# Run the loop on the wall clock, paced by the backend's blocking read (as on a robot).
loop:
  clock: realtime
