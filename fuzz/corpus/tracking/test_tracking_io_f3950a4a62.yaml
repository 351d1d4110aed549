t,x,y,psi,v
0,0,0,0,0
