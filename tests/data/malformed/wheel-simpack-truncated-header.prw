! *************************************************
! ***        SIMPACK Rail-Wheel Profile         ***
! *************************************************
! File Name      : MBench_S1002_v3.prw
! Creation Date  : 2011-03-11 11:19:17

! *************************************************
! ***               Header Data                 ***
! *************************************************
  header.begin
    version       =  1                       ! Version flag
    type          =  1                       ! 0=rail profile, 1=wheel profile
  header.end

! *************************************************
! ***    Processing Data and Profile Points     ***
! *************************************************
  spline.begin
    approx.smooth  = +0.000000000000000e+00   ! Approximation smoothing value
    file           = 'S1002_v3.whe.txt'                      ! Original data file
    file.mtime     =  0                       ! Time of last modification in seconds since (00:00:00 1970-01-01 UTC)
