<?xml version="1.0"?>
<!-- expect: the root element is `<model>`, not `<robot>` @ 3:1 -->
<model name="bad">
  <link name="base"/>
</model>
