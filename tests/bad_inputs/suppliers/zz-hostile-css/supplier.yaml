manufacturer: Style</td></tr></table><style>*{background:url(http://127.0.0.1:9/x.png)}</style>
contact: javascript:alert(1)
notes: 'div { background-image: url("file:///etc/passwd") } @import url(http://127.0.0.1:9/a.css); <div style="background:url(http://127.0.0.1:9/y.png)">styled</div> {{ 7*7 }} {% if true %}jinja-ran{% endif %} ${7*7} \"><p>broken out</p>'
positions:
  front:
    model: url(http://127.0.0.1:9/m.png)
    size: 7.00-12"><script>x()</script>
    mass_kg: 58.1
    drop_height_m: 0.25
    files:
    - front_drop1.uff
