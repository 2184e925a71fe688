# The scripted GameController of `dribble sim match` (format: dribble/offline/fakes/gamecontroller_script.py).
# Only the fixed part of the game is scripted: the start, one penalty for our robot. SET, PLAYING, goals and set
# plays come from the simulated referee (dribble/offline/sim/referee.py); the match ends (FINISHED) after
# --minutes. Team 0 is gamecontroller.team_number, player 2 gamecontroller.player_number (the defaults).
# Competition values: GameController3 v5.0.0 Champions Cup (config/champions_cup/params.yaml), with its "No Delay"
# test option (goal_delay_s, playing_delay_s 0): the simulated robot cannot hear the referee's whistle.
end_s: 3600.0
game:
  teams:
    - {number: 0, field_player_colour: blue, goalkeeper_colour: yellow, goalkeeper: 1}
    - {number: 70, field_player_colour: red, goalkeeper_colour: black, goalkeeper: 1}
  first_kick_off_team: 0
  players_per_team: 7
  long_game: false
  half_duration_s: 600.0
  ready_duration_s: 45.0
  kick_off_duration_s: 10.0
  set_play_duration_s: 30.0
  goal_delay_s: 0.0
  playing_delay_s: 0.0
  hide_kicking_side: true
  message_budget: 1200
states:
  - {at_s: 2.0, state: standby}
  - {at_s: 4.0, state: ready}          # kick-off for team 0; the referee: SET when the robot stands, PLAYING 5 s later
kick_offs: []
goals: []
set_plays: []
penalties:
  - {at_s: 50.0, team: 0, player: 2, penalty: player_pushing, duration_s: 45.0}   # GC3: pushing 45 s;
                                       # while the robot dribbles from its kick-off
