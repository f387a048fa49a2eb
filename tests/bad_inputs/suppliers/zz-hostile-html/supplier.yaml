manufacturer: <script>alert("forkride")</script>Evil Tyres <b>&amp;</b> Co
contact: <a href="http://127.0.0.1:9/phish">Call us</a> <img src="file:///etc/passwd">
notes: Drops on the steel plate. <img src="file:///etc/passwd"> <iframe src="file:///etc/hostname"></iframe> <link rel="stylesheet" href="http://127.0.0.1:9/evil.css"> <object data="http://127.0.0.1:9/x.svg"></object> <svg onload="alert(1)"><image href="file:///etc/passwd"/></svg>
positions:
  front:
    model: <b>Bold</b> "Q" & <i>Co</i>
    size: 7.00-12"><script>x()</script>
    mass_kg: 58.1
    drop_height_m: 0.25
    files:
    - front_drop1.uff
