<robot name="broken">
  <link name="palm">
</robot
