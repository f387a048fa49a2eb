truck: TCM 25 counterbalance truck, demo unit (fictional)
test_date: '2026-10-20'
tires: cushionline
seat_behind_front_axle_m: 0.95
seat: Mechanical suspension seat, driver 78 kg (fictional)
rides:
- file: unloaded_080.csv
  load_case: unloaded
  speed_m_per_s: 0.8
  channels:
    seat_base: floor Z
    seat_pad: seat pad Z
- file: unloaded_095.csv
  load_case: unloaded
  speed_m_per_s: 0.95
  channels:
    seat_base: floor Z
    seat_pad: seat pad Z
- file: unloaded_110.txt
  load_case: unloaded
  speed_m_per_s: 1.1
  channels:
    seat_base: 2
    seat_pad: 1
- file: loaded_080.uff
  load_case: loaded
  speed_m_per_s: 0.8
  channels:
    seat_base: floor Z
    seat_pad: seat pad Z
- file: loaded_095.uff
  load_case: loaded
  speed_m_per_s: 0.95
  channels:
    seat_base: floor Z
    seat_pad: seat pad Z
- file: loaded_110.csv
  load_case: loaded
  speed_m_per_s: 1.1
  channels:
    seat_base: floor Z
    seat_pad: seat pad Z
